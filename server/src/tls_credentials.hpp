#pragma once
// wheelset-server's transport security: TLS with the certificate and key of --tls-cert/--tls-key,
// mutual TLS (client certificates required and verified against --tls-client-ca) when that is
// given. The files are re-read while the server runs (gRPC's FileWatcherCertificateProvider), so
// a renewed certificate is served without a restart.

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>

namespace wheelset::server {

// How often gRPC re-reads the certificate files: a renewed certificate (or a changed client CA)
// is in use within this; reading three small files this often costs nothing.
inline constexpr unsigned kCertificateRefreshSeconds = 5;

struct TlsFiles {
  std::string cert;       ///< --tls-cert: PEM certificate chain, the server's first
  std::string key;        ///< --tls-key: its PEM private key
  std::string client_ca;  ///< --tls-client-ca: PEM CA bundle for client certificates ("" none)
  bool enabled() const { return !cert.empty() || !key.empty(); }
  bool mutual() const { return !client_ca.empty(); }
};

/// "" when the files can serve: cert and key given together, client CA only with them, each
/// readable and holding a PEM block of its kind. Otherwise the message, naming the flag, its file
/// and the rule.
std::string checkTlsFiles(const TlsFiles& files);

/// TLS credentials re-reading `files` every kCertificateRefreshSeconds; with a client CA, client
/// certificates are required and verified (mutual TLS). `files` must have passed checkTlsFiles.
std::shared_ptr<grpc::ServerCredentials> tlsServerCredentials(const TlsFiles& files);

}  // namespace wheelset::server

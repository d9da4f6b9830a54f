#include "tls_credentials.hpp"

#include <grpc/grpc_security_constants.h>
#include <grpcpp/security/tls_certificate_provider.h>
#include <grpcpp/security/tls_credentials_options.h>

#include <fstream>
#include <sstream>

namespace wheelset::server {

namespace {

// What a file must hold (a PEM block's header), checked at start: gRPC would only log a bad file
// and fail every handshake later.
std::string checkPem(const std::string& flag, const std::string& path, const std::string& marker,
                     const std::string& kind) {
  std::ifstream in(path);
  if (!in) return flag + " '" + path + "': cannot be read (the " + kind + " must be a readable file)";
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find(marker) == std::string::npos)
    return flag + " '" + path + "': no '" + marker + "' block (the " + kind + " must be PEM)";
  return "";
}

}  // namespace

std::string checkTlsFiles(const TlsFiles& files) {
  if (files.cert.empty() != files.key.empty())
    return files.cert.empty() ? "--tls-key needs --tls-cert (the certificate and its key go together)"
                              : "--tls-cert needs --tls-key (the certificate and its key go together)";
  if (files.mutual() && !files.enabled())
    return "--tls-client-ca needs --tls-cert and --tls-key (mutual TLS is TLS with client certificates)";
  if (!files.enabled()) return "";
  // "PRIVATE KEY-----" matches PKCS#8 ("BEGIN PRIVATE KEY") and the RSA/EC forms alike.
  for (const std::string& e :
       {checkPem("--tls-cert", files.cert, "-----BEGIN CERTIFICATE-----", "certificate chain"),
        checkPem("--tls-key", files.key, "PRIVATE KEY-----", "private key"),
        files.mutual() ? checkPem("--tls-client-ca", files.client_ca, "-----BEGIN CERTIFICATE-----", "client CA bundle")
                       : std::string()})
    if (!e.empty()) return e;
  return "";
}

std::shared_ptr<grpc::ServerCredentials> tlsServerCredentials(const TlsFiles& files) {
  auto provider = std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
      files.key, files.cert, files.client_ca, kCertificateRefreshSeconds);
  grpc::experimental::TlsServerCredentialsOptions options(provider);
  options.watch_identity_key_cert_pairs();
  if (files.mutual()) {
    options.watch_root_certs();
    options.set_cert_request_type(GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  } else {
    options.set_cert_request_type(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  }
  return grpc::experimental::TlsServerCredentials(options);
}

}  // namespace wheelset::server

#include "remote_tls.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "remote_client.hpp"

namespace wheelset::cli {

namespace {

// A file's contents, checked to hold a PEM block of its kind (a wrong file would otherwise
// surface later as a handshake failure that names nothing).
std::string readPem(const Args& a, const std::string& option, const std::string& marker) {
  const std::string path = a.text(option, "");
  if (path.empty()) return "";
  std::ifstream in(path);
  if (!in) throw RemoteError(kExitInvalidInput, "--" + option + " '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find(marker) == std::string::npos)
    throw RemoteError(kExitInvalidInput, "--" + option + " '" + path + "' holds no '" + marker + "' block (PEM expected)");
  return text.str();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

std::set<std::string> tlsOptionNames() { return {"tls-ca", "tls-cert", "tls-key", "tls-server-name"}; }

ClientTls clientTlsFromArgs(const Args& a) {
  ClientTls tls;
  if (a.has("tls-cert") != a.has("tls-key"))
    throw RemoteError(kExitInvalidInput, std::string(a.has("tls-cert") ? "--tls-cert needs --tls-key"
                                                                         : "--tls-key needs --tls-cert") +
                                             " (a client certificate and its private key go together)");
  tls.enabled = a.has("tls-ca") || a.has("tls-cert");
  if (a.has("tls-server-name") && !tls.enabled)
    throw RemoteError(kExitInvalidInput, "--tls-server-name needs TLS: give --tls-ca (or a client certificate)");
  tls.ca_pem = readPem(a, "tls-ca", "-----BEGIN CERTIFICATE-----");
  tls.cert_pem = readPem(a, "tls-cert", "-----BEGIN CERTIFICATE-----");
  tls.key_pem = readPem(a, "tls-key", "PRIVATE KEY-----");  // PKCS#8, RSA and EC keys alike
  tls.server_name = a.text("tls-server-name", "");
  return tls;
}

std::shared_ptr<grpc::ChannelCredentials> channelCredentials(const ClientTls& tls, grpc::ChannelArguments* args) {
  if (!tls.enabled) return grpc::InsecureChannelCredentials();
  if (!tls.server_name.empty()) args->SetSslTargetNameOverride(tls.server_name);
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = tls.ca_pem;
  options.pem_private_key = tls.key_pem;
  options.pem_cert_chain = tls.cert_pem;
  return grpc::SslCredentials(options);
}

std::string tlsHint(bool tls, const std::string& grpc_message) {
  const std::string m = lower(grpc_message);
  const bool handshake = m.find("handshake") != std::string::npos || m.find("ssl") != std::string::npos ||
                         m.find("certificate") != std::string::npos || m.find("tls") != std::string::npos;
  if (tls && handshake)
    return " [TLS handshake failed: does the server's certificate chain to --tls-ca, is it valid now, and does it name "
           "the host (or --tls-server-name)? With mutual TLS the server must accept --tls-cert]";
  // A server that closes the connection in the handshake (gRPC: "Socket closed") refused it: a
  // TLS server a plaintext client, a mutual-TLS server a client without an accepted certificate.
  // A server that is down refuses the connection instead, and needs no hint.
  if (m.find("socket closed") == std::string::npos) return "";
  return tls ? " [the server closed the TLS connection: under mutual TLS it needs a client certificate "
               "(--tls-cert, --tls-key) signed by a CA it trusts]"
             : " [if the server speaks TLS, connect with --tls-ca FILE (its CA): it refuses plaintext]";
}

}  // namespace wheelset::cli

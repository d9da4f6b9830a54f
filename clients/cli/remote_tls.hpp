#pragma once
// TLS towards wheelset-server (--tls-ca, --tls-cert/--tls-key, --tls-server-name): the channel
// credentials of a RemoteClient. --tls-ca or a client certificate switches the connection to TLS;
// without them it is plaintext (a server on loopback).

#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <memory>
#include <set>
#include <string>

#include "args.hpp"

namespace wheelset::cli {

struct ClientTls {
  std::string ca_pem;       ///< --tls-ca: the CA bundle the server's certificate must chain to ("" the system's)
  std::string cert_pem;     ///< --tls-cert: this client's certificate chain, for mutual TLS
  std::string key_pem;      ///< --tls-key: its private key
  std::string server_name;  ///< --tls-server-name: the name checked in the server's certificate ("" the host)
  bool enabled = false;
};

/// The TLS options' names (without "--"), accepted wherever --server is.
std::set<std::string> tlsOptionNames();

/// The options read: the files' contents. RemoteError(2) naming the option when a file cannot be
/// read or holds no PEM block, --tls-cert comes without --tls-key (or the reverse), or
/// --tls-server-name without TLS.
ClientTls clientTlsFromArgs(const Args& a);

/// TLS credentials for `tls` (enabled), or plaintext ones; the name override goes in `args`.
std::shared_ptr<grpc::ChannelCredentials> channelCredentials(const ClientTls& tls, grpc::ChannelArguments* args);

/// A hint added to an UNAVAILABLE call's message: what to check when the TLS handshake failed or
/// when a plaintext client meets a TLS server ("" when the message shows neither).
std::string tlsHint(bool tls, const std::string& grpc_message);

}  // namespace wheelset::cli

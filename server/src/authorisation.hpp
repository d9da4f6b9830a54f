#pragma once
// Who is calling, and whether that caller may make this call.
//
// Authentication (authenticate): the metadata `authorization: Bearer <token>` (users.hpp: the
// token's SHA-256 looked up in the store), or, under mutual TLS, the verified client
// certificate's subject common name naming an active user. A certificate naming a user and a
// token of another user: UNAUTHENTICATED (one call, one identity). A certificate whose name is
// no user's identifies nobody (a token may still do so). No user ever added to the store: the
// server is open, every call is the user "" with the role admin (main.cpp warns at start-up).
//
// Authorisation (authorise): one table, RPC -> the least role that may make it (rpcRoles); an
// RPC missing from it is refused for everyone (INTERNAL), and a test checks that every RPC of
// wheelset.v1.WheelsetService has an entry. A submitter may cancel only the jobs it owns
// (mayCancel); admin alone deletes.
//
// Every call is looked up afresh, so a user added or revoked with `wheelset-server users` counts
// from the next call; a WatchJob stream looks its caller up again at every poll (250 ms) and ends
// UNAUTHENTICATED once revoked; a GetJobResult stream already open runs to its end (bounded by
// the result's size).

#include <grpcpp/server_context.h>

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "users.hpp"

namespace wheelset::server {

struct Caller {
  std::string name;  // "" on an open server
  Role role = Role::kViewer;
};

/// What a call presents.
struct Credentials {
  std::optional<std::string> authorization;     // the `authorization` metadata, as sent
  std::optional<std::string> certificate_name;  // a verified client certificate's common name
};
Credentials credentialsOf(const grpc::ServerContext& ctx);

/// The caller, or RpcError UNAUTHENTICATED saying why (no credentials, a malformed header, an
/// unknown or revoked token, a certificate naming no active user, conflicting identities).
Caller authenticate(UserTable& users, const Credentials& credentials);

/// Every RPC of wheelset.v1.WheelsetService (by method name) -> the least role allowed.
const std::map<std::string, Role, std::less<>>& rpcRoles();
/// RpcError PERMISSION_DENIED naming the user, the role and the call when the caller's role is
/// below the RPC's; INTERNAL for an RPC without an entry.
void authorise(const Caller& caller, std::string_view rpc);
/// CancelJob of a job owned by `owner`: an admin always, a submitter its own jobs only
/// (PERMISSION_DENIED otherwise, naming the user, the role, the call and the owner).
void authoriseCancel(const Caller& caller, const std::string& job_id, const std::string& owner);

/// The caller of the call the current thread is handling (the service's synchronous handlers
/// run on one thread per call), set for the handler's duration.
class CallerScope {
 public:
  explicit CallerScope(const Caller* caller);
  ~CallerScope();
  CallerScope(const CallerScope&) = delete;
  CallerScope& operator=(const CallerScope&) = delete;

 private:
  const Caller* previous_;
};
/// The current call's caller; the open server's admin "" outside any call (the tests' JobManager).
const Caller& currentCaller();

}  // namespace wheelset::server

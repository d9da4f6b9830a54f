#include "authorisation.hpp"

#include <grpcpp/security/auth_context.h>

#include "rpc_error.hpp"

namespace wheelset::server {

namespace {

constexpr std::string_view kBearer = "Bearer ";
// gRPC's name of a verified peer certificate's subject common name (grpc_security_constants.h).
constexpr const char* kCommonNameProperty = "x509_common_name";

thread_local const Caller* t_caller = nullptr;

RpcError unauthenticated(const std::string& why) { return RpcError(grpc::StatusCode::UNAUTHENTICATED, why); }

std::string describe(const Caller& c) {
  return "user '" + c.name + "' (role " + roleName(c.role) + ")";
}

}  // namespace

Credentials credentialsOf(const grpc::ServerContext& ctx) {
  Credentials c;
  const auto& md = ctx.client_metadata();
  if (auto it = md.find("authorization"); it != md.end()) c.authorization = std::string(it->second.data(), it->second.size());
  const auto auth = ctx.auth_context();
  if (auth && auth->IsPeerAuthenticated()) {  // a client certificate verified against --tls-client-ca
    const auto names = auth->FindPropertyValues(kCommonNameProperty);
    if (!names.empty()) c.certificate_name = std::string(names.front().data(), names.front().size());
  }
  return c;
}

Caller authenticate(UserTable& users, const Credentials& credentials) {
  if (users.empty()) return Caller{"", Role::kAdmin};  // open: no user was ever added
  std::optional<User> by_token, by_certificate;
  if (credentials.authorization) {
    const std::string& h = *credentials.authorization;
    if (h.compare(0, kBearer.size(), kBearer) != 0 || h.size() == kBearer.size())
      throw unauthenticated("the metadata 'authorization' is not 'Bearer <token>'");
    by_token = users.byToken(std::string_view(h).substr(kBearer.size()));
    if (!by_token) throw unauthenticated("the bearer token is unknown or revoked");
  }
  if (credentials.certificate_name) by_certificate = users.byName(*credentials.certificate_name);
  if (by_token && by_certificate && by_token->name != by_certificate->name)
    throw unauthenticated("the bearer token is user '" + by_token->name + "' but the client certificate names user '" +
                          by_certificate->name + "'; one identity per call");
  if (by_token) return Caller{by_token->name, by_token->role};
  if (by_certificate) return Caller{by_certificate->name, by_certificate->role};
  if (credentials.certificate_name)
    throw unauthenticated("the client certificate's common name '" + *credentials.certificate_name +
                          "' is no active user, and no bearer token was sent");
  throw unauthenticated("metadata 'authorization: Bearer <token>' (or a client certificate naming a user) is required");
}

const std::map<std::string, Role, std::less<>>& rpcRoles() {
  // viewer: read and watch; submitter: compute and start jobs (cancel its own: authoriseCancel);
  // admin: everything, deletion included. The health and reflection services are gRPC's own,
  // outside this service: open to every client (a load balancer's or container's health check).
  static const std::map<std::string, Role, std::less<>> table = {
      {"GetModelInfo", Role::kViewer},
      {"GetJob", Role::kViewer},
      {"ListJobs", Role::kViewer},
      {"WatchJob", Role::kViewer},
      {"GetJobResult", Role::kViewer},
      {"Evaluate", Role::kSubmitter},
      {"BatchEvaluate", Role::kSubmitter},
      {"Modes", Role::kSubmitter},
      {"Receptance", Role::kSubmitter},
      {"TrackReceptance", Role::kSubmitter},
      {"VerticalFrf", Role::kSubmitter},
      {"VerticalSpectra", Role::kSubmitter},
      {"ContactForces", Role::kSubmitter},
      {"CreepCurve", Role::kSubmitter},
      {"StationaryRegimes", Role::kSubmitter},
      {"Stability", Role::kSubmitter},
      {"LinearForcedResponse", Role::kSubmitter},
      {"Parameters", Role::kSubmitter},
      {"MotorCharacteristic", Role::kSubmitter},
      {"Campbell", Role::kSubmitter},
      {"StartStudy", Role::kSubmitter},
      {"StartOptimisation", Role::kSubmitter},
      {"StartForced", Role::kSubmitter},
      {"StartAnalysis", Role::kSubmitter},
      {"RerunJob", Role::kSubmitter},
      {"CancelJob", Role::kSubmitter},  // and then its own jobs only
      {"DeleteJob", Role::kAdmin},
  };
  return table;
}

void authorise(const Caller& caller, std::string_view rpc) {
  const auto& table = rpcRoles();
  const auto it = table.find(rpc);
  if (it == table.end())
    throw RpcError(grpc::StatusCode::INTERNAL, "the call " + std::string(rpc) + " has no role in the server's table");
  if (caller.role < it->second)
    throw RpcError(grpc::StatusCode::PERMISSION_DENIED, describe(caller) + " may not call " + std::string(rpc) +
                                                            ": it needs the role " + roleName(it->second) + " or above");
}

void authoriseCancel(const Caller& caller, const std::string& job_id, const std::string& owner) {
  if (caller.role >= Role::kAdmin || caller.name == owner) return;
  throw RpcError(grpc::StatusCode::PERMISSION_DENIED,
                 describe(caller) + " may not call CancelJob on job " + job_id + " of user '" + owner +
                     "': a submitter cancels its own jobs, an admin any");
}

CallerScope::CallerScope(const Caller* caller) : previous_(t_caller) { t_caller = caller; }
CallerScope::~CallerScope() { t_caller = previous_; }

const Caller& currentCaller() {
  static const Caller kOpen{"", Role::kAdmin};
  return t_caller ? *t_caller : kOpen;
}

}  // namespace wheelset::server

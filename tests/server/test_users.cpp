// Users and roles (server/src/users.cpp, authorisation.cpp, store_schema.cpp's version 3): the
// users table (add, list, revoke; the token's hash stored, never the token), the tokens, the
// migration of a version-2 store keeping its jobs (owner ''), authentication from a token or a
// certificate name (a fake identity: no TLS here), and the table of RPCs, which must name every
// method of wheelset.v1.WheelsetService.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <google/protobuf/descriptor.h>

#include <set>
#include <string>

#include "authorisation.hpp"
#include "job_store.hpp"
#include "log.hpp"
#include "rpc_error.hpp"
#include "store_fixtures.hpp"
#include "temp_store.hpp"
#include "users.hpp"
#include "wheelset/numerics/validation.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;
using wheelset::test::queuedJob;

namespace {

class UsersTest : public ::testing::Test {
 protected:
  void SetUp() override { ws::setLogEnabled(false); }
  void TearDown() override { ws::setLogEnabled(true); }
  // The column of every users row, read beside the store.
  std::vector<std::string> column(const char* sql) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    std::vector<std::string> out;
    while (sqlite3_step(s) == SQLITE_ROW) out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
    sqlite3_finalize(s);
    sqlite3_close(db);
    return out;
  }
  wheelset::test::TempStorePath temp_{"wheelset_users"};
  const std::string& path_ = temp_.path();
};

ws::Credentials bearer(const std::string& token) { return {"Bearer " + token, std::nullopt}; }

grpc::StatusCode codeOf(const std::function<void()>& f) { return wheelset::test::codeOf(f); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Tokens, AreThePrefixAnd64HexDigitsAndDifferEachTime) {
  const std::string a = ws::newToken(), b = ws::newToken();
  ASSERT_EQ(a.size(), ws::kTokenPrefix.size() + 2 * ws::kTokenRandomBytes);
  EXPECT_EQ(a.rfind(ws::kTokenPrefix, 0), 0u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef", ws::kTokenPrefix.size()), std::string::npos) << a;
  EXPECT_NE(a, b);
}

TEST(Tokens, Sha256MatchesTheStandardTestVector) {
  // FIPS 180-2's "abc" example.
  EXPECT_EQ(ws::sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(ws::sameDigest("abc", "abc"));
  EXPECT_FALSE(ws::sameDigest("abc", "abd"));
  EXPECT_FALSE(ws::sameDigest("abc", "ab"));
}

TEST(UserNames, BadNamesAreRefusedNamingTheFieldTheValueAndTheRule) {
  for (const std::string& ok : {std::string("alice"), std::string("a.b-c_d@example.org"),
                                std::string(ws::kMaxUserNameChars, 'x')})
    EXPECT_NO_THROW(ws::validateUserName(ok)) << ok;
  for (const std::string& bad : {std::string(), std::string("a b"), std::string("al'ice"),
                                std::string(ws::kMaxUserNameChars + 1, 'x')}) {
    try {
      ws::validateUserName(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const wheelset::ValidationError& e) {
      EXPECT_EQ(e.field(), "name");
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
      EXPECT_NE(e.rule().find("A-Z a-z 0-9"), std::string::npos) << e.rule();
    }
  }
}

TEST_F(UsersTest, AddListRevokeStoresTheHashNeverTheToken) {
  { ws::JobStore store(path_); }  // creates the store (version 3)
  ws::UserTable users(path_);
  EXPECT_TRUE(users.empty());
  const std::string alice = users.add("alice", ws::Role::kSubmitter);
  const std::string bob = users.add("bob", ws::Role::kViewer);
  EXPECT_FALSE(users.empty());
  // An active name again: refused, naming it; the first token keeps working.
  EXPECT_NE(messageOf([&] { users.add("alice", ws::Role::kAdmin); }).find("'alice' exists already"), std::string::npos);
  ASSERT_TRUE(users.byToken(alice).has_value());
  EXPECT_EQ(users.byToken(alice)->name, "alice");
  EXPECT_EQ(users.byToken(alice)->role, ws::Role::kSubmitter);
  EXPECT_EQ(users.byToken(bob)->role, ws::Role::kViewer);
  EXPECT_FALSE(users.byToken(alice + "x").has_value());
  EXPECT_FALSE(users.byToken("").has_value());

  const auto hashes = column("SELECT token_sha256 FROM users ORDER BY name");
  ASSERT_EQ(hashes.size(), 2u);
  EXPECT_EQ(hashes[0], ws::sha256Hex(alice));
  EXPECT_EQ(hashes[1], ws::sha256Hex(bob));
  for (const auto& row : column("SELECT name || role || token_sha256 || created_unix_ms FROM users"))
    for (const auto& token : {alice, bob}) EXPECT_EQ(row.find(token.substr(ws::kTokenPrefix.size())), std::string::npos);

  const auto listed = users.list();
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].name, "alice");
  EXPECT_EQ(listed[0].revoked_unix_ms, 0);
  EXPECT_GT(listed[0].created_unix_ms, 0);

  users.revoke("alice");
  EXPECT_FALSE(users.byToken(alice).has_value());  // at once: looked up per call
  EXPECT_FALSE(users.byName("alice").has_value());
  EXPECT_GT(users.list()[0].revoked_unix_ms, 0);
  EXPECT_FALSE(users.empty());  // revoking everyone does not open the server
  EXPECT_NE(messageOf([&] { users.revoke("alice"); }).find("no active user named 'alice'"), std::string::npos);
  EXPECT_NE(messageOf([&] { users.revoke("carol"); }).find("no active user named 'carol'"), std::string::npos);
  // A revoked name added again: a new token; the old one stays dead.
  const std::string alice2 = users.add("alice", ws::Role::kAdmin);
  EXPECT_EQ(users.byToken(alice2)->role, ws::Role::kAdmin);
  EXPECT_FALSE(users.byToken(alice).has_value());
}

TEST_F(UsersTest, TheTableIsWrittenWhileAServerHoldsTheStore) {
  ws::JobStore server_store(path_);  // holds the store's lock, as a running server does
  ws::UserTable users(path_);        // a `users` command beside it
  const std::string t = users.add("alice", ws::Role::kAdmin);
  ws::UserTable servers_view(path_);
  EXPECT_EQ(servers_view.byToken(t)->name, "alice");
}

TEST_F(UsersTest, AVersionTwoStoreIsMigratedKeepingItsJobsWithOwnerEmpty) {
  wheelset::test::writeOldStore(path_, 2);  // one job, no owner column, no users table
  EXPECT_THROW(ws::UserTable{path_}, std::runtime_error);  // version 2: no users table yet
  {
    ws::JobStore store(path_);
    const auto old = store.get("job-old");
    ASSERT_TRUE(old.has_value());
    EXPECT_EQ(old->state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(old->owner(), "");
    EXPECT_EQ(old->request().forced().outputs(0), "traction_force_rms_time_n");
    v1::Job mine = queuedJob("job-new");
    mine.set_owner("alice");
    store.insert(mine);
    EXPECT_EQ(store.get("job-new")->owner(), "alice");
    EXPECT_EQ(store.list(v1::JOB_STATE_UNSPECIFIED, 10, "", false).jobs.at(0).owner(), "alice");
  }
  EXPECT_EQ(column("SELECT value FROM meta WHERE key = 'schema_version'").at(0), "3");
  ws::UserTable users(path_);
  EXPECT_TRUE(users.empty());  // migrated: open until a user is added
}

TEST_F(UsersTest, CallersAreTheirTokensOrCertificatesAndConflictsAreRefused) {
  { ws::JobStore store(path_); }
  ws::UserTable users(path_);
  // No users: open, every call admin "" whatever it sends.
  EXPECT_EQ(ws::authenticate(users, {}).role, ws::Role::kAdmin);
  EXPECT_EQ(ws::authenticate(users, bearer("junk")).name, "");

  const std::string alice = users.add("alice", ws::Role::kSubmitter);
  const std::string bob = users.add("bob", ws::Role::kViewer);
  EXPECT_EQ(ws::authenticate(users, bearer(alice)).name, "alice");
  EXPECT_EQ(ws::authenticate(users, {std::nullopt, "bob"}).role, ws::Role::kViewer);  // mutual TLS
  EXPECT_EQ(ws::authenticate(users, {"Bearer " + alice, "alice"}).name, "alice");     // both, agreeing
  EXPECT_EQ(ws::authenticate(users, {"Bearer " + alice, "build-host"}).name, "alice");  // a CN naming no user

  const auto refused = [&](const ws::Credentials& c, const std::string& says) {
    try {
      ws::authenticate(users, c);
      ADD_FAILURE() << "authenticated; expected: " << says;
    } catch (const ws::RpcError& e) {
      EXPECT_EQ(e.code(), grpc::StatusCode::UNAUTHENTICATED);
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({}, "'authorization: Bearer <token>'");
  refused(bearer("wst_unknown"), "unknown or revoked");
  refused({alice, std::nullopt}, "is not 'Bearer <token>'");  // no scheme
  refused({"Bearer ", std::nullopt}, "is not 'Bearer <token>'");
  refused({"Bearer " + alice, "bob"}, "user 'alice' but the client certificate names user 'bob'");
  refused({std::nullopt, "carol"}, "'carol' is no active user");
  users.revoke("bob");
  refused(bearer(bob), "unknown or revoked");
  refused({std::nullopt, "bob"}, "'bob' is no active user");
}

TEST(Roles, EveryRpcOfTheServiceHasARoleAndTheTableNamesNoOther) {
  const auto* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName("wheelset.v1.WheelsetService");
  ASSERT_NE(service, nullptr);
  std::set<std::string> methods;
  for (int i = 0; i < service->method_count(); ++i) {
    methods.insert(service->method(i)->name());
    EXPECT_TRUE(ws::rpcRoles().count(service->method(i)->name())) << service->method(i)->name() << " has no role";
  }
  for (const auto& [rpc, role] : ws::rpcRoles()) EXPECT_TRUE(methods.count(rpc)) << rpc << " is no RPC of the service";
  // An RPC missing from the table is refused for everyone, admin included.
  EXPECT_EQ(codeOf([] { ws::authorise({"root", ws::Role::kAdmin}, "NoSuchRpc"); }), grpc::StatusCode::INTERNAL);
}

TEST(Roles, ViewersReadSubmittersComputeAndStartAdminsDelete) {
  const ws::Caller viewer{"v", ws::Role::kViewer}, submitter{"s", ws::Role::kSubmitter}, admin{"a", ws::Role::kAdmin};
  for (const char* rpc : {"GetModelInfo", "GetJob", "ListJobs", "WatchJob", "GetJobResult"})
    for (const auto* c : {&viewer, &submitter, &admin}) EXPECT_NO_THROW(ws::authorise(*c, rpc)) << rpc;
  for (const char* rpc : {"Evaluate", "BatchEvaluate", "Modes", "StartStudy", "StartAnalysis", "RerunJob", "CancelJob"}) {
    EXPECT_EQ(codeOf([&] { ws::authorise(viewer, rpc); }), grpc::StatusCode::PERMISSION_DENIED) << rpc;
    EXPECT_NO_THROW(ws::authorise(submitter, rpc)) << rpc;
  }
  EXPECT_EQ(codeOf([&] { ws::authorise(submitter, "DeleteJob"); }), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NO_THROW(ws::authorise(admin, "DeleteJob"));
  const std::string m = messageOf([&] { ws::authorise(viewer, "StartStudy"); });
  EXPECT_NE(m.find("user 'v' (role viewer) may not call StartStudy"), std::string::npos) << m;
  EXPECT_NE(m.find("needs the role submitter"), std::string::npos) << m;
  // CancelJob: a submitter its own jobs; an admin anyone's.
  EXPECT_NO_THROW(ws::authoriseCancel(submitter, "job-1", "s"));
  EXPECT_NO_THROW(ws::authoriseCancel(admin, "job-1", "s"));
  EXPECT_EQ(codeOf([&] { ws::authoriseCancel(submitter, "job-1", "other"); }), grpc::StatusCode::PERMISSION_DENIED);
  const std::string c = messageOf([&] { ws::authoriseCancel(submitter, "job-1", "other"); });
  EXPECT_NE(c.find("user 's' (role submitter) may not call CancelJob on job job-1 of user 'other'"), std::string::npos) << c;
}

}  // namespace

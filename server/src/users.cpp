#include "users.hpp"

#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <sys/random.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "job_store.hpp"
#include "sqlite_statement.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

namespace {

using sqlite::exec;
using sqlite::Stmt;
using sqlite::Transaction;

// A server's job-store connection holding the write lock (a result of hundreds of MB being
// written) is the longest wait a users command or a lookup meets.
constexpr int kBusyTimeoutMs = 10000;

std::string hex(const unsigned char* bytes, std::size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (std::size_t i = 0; i < n; ++i) {
    s[2 * i] = kDigits[bytes[i] >> 4];
    s[2 * i + 1] = kDigits[bytes[i] & 0xf];
  }
  return s;
}

bool nameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '@' || c == '-';
}

User readUser(Stmt& q) {
  User u;
  u.name = q.text(0);
  u.role = parseRole(q.text(1)).value_or(Role::kViewer);  // only add() writes it
  u.created_unix_ms = q.integer(2);
  u.revoked_unix_ms = q.integer(3);
  return u;
}

constexpr const char* kUserColumns = "name, role, created_unix_ms, revoked_unix_ms";

}  // namespace

const char* roleName(Role r) {
  switch (r) {
    case Role::kViewer: return "viewer";
    case Role::kSubmitter: return "submitter";
    case Role::kAdmin: return "admin";
  }
  return "?";
}

std::optional<Role> parseRole(std::string_view text) {
  for (Role r : {Role::kViewer, Role::kSubmitter, Role::kAdmin})
    if (text == roleName(r)) return r;
  return std::nullopt;
}

void validateUserName(const std::string& name) {
  bool ok = !name.empty() && name.size() <= kMaxUserNameChars;
  for (char c : name) ok = ok && nameChar(c);
  if (!ok)
    throw ValidationError("name", "'" + name + "'",
                          "1 to " + std::to_string(kMaxUserNameChars) + " characters of A-Z a-z 0-9 . _ @ -");
}

std::string newToken() {
  unsigned char bytes[kTokenRandomBytes];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("getrandom failed: ") + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
  return std::string(kTokenPrefix) + hex(bytes, sizeof bytes);
}

std::string sha256Hex(std::string_view text) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest);
  return hex(digest, sizeof digest);
}

bool sameDigest(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

UserTable::UserTable(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no job store '" + path + "'");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open the job store '" + path + "': " + m);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  std::string version;
  try {
    Stmt v(db_, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (v.step()) version = v.text(0);
  } catch (const std::exception&) {
    // no meta table: not a job store (reported below)
  }
  if (version != std::to_string(JobStore::kSchemaVersion)) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("the job store '" + path + "' has schema version '" + version + "'; users need version " +
                             std::to_string(JobStore::kSchemaVersion) + " (start this version's server on it once)");
  }
}

UserTable::~UserTable() { sqlite3_close(db_); }

std::string UserTable::add(const std::string& name, Role role) {
  validateUserName(name);
  const std::string token = newToken();
  std::lock_guard lock(mutex_);
  Transaction t(db_);
  {
    Stmt q(db_, "SELECT revoked_unix_ms FROM users WHERE name = ?");
    q.bind(1, name);
    if (q.step() && q.integer(0) == 0)
      throw std::runtime_error("a user named '" + name + "' exists already (revoke it first to give it a new token)");
  }
  Stmt(db_,
       "INSERT INTO users(name, role, token_sha256, created_unix_ms, revoked_unix_ms) VALUES(?, ?, ?, ?, 0) "
       "ON CONFLICT(name) DO UPDATE SET role = excluded.role, token_sha256 = excluded.token_sha256, "
       "created_unix_ms = excluded.created_unix_ms, revoked_unix_ms = 0")
      .bind(1, name).bind(2, std::string(roleName(role))).bind(3, sha256Hex(token)).bind(4, nowUnixMs()).step();
  t.commit();
  return token;
}

void UserTable::revoke(const std::string& name) {
  std::lock_guard lock(mutex_);
  Transaction t(db_);
  Stmt q(db_, "UPDATE users SET revoked_unix_ms = ? WHERE name = ? AND revoked_unix_ms = 0");
  q.bind(1, nowUnixMs()).bind(2, name).step();
  if (sqlite3_changes(db_) != 1) throw std::runtime_error("no active user named '" + name + "' (see 'users list')");
  t.commit();
}

std::vector<User> UserTable::list() {
  std::lock_guard lock(mutex_);
  Stmt q(db_, (std::string("SELECT ") + kUserColumns + " FROM users ORDER BY name").c_str());
  std::vector<User> users;
  while (q.step()) users.push_back(readUser(q));
  return users;
}

std::optional<User> UserTable::byToken(std::string_view token) {
  const std::string digest = sha256Hex(token);
  std::lock_guard lock(mutex_);
  // The index lookup's timing depends on the digest of what the client sent, not on a secret;
  // the comparison after it is constant-time all the same.
  Stmt q(db_, (std::string("SELECT ") + kUserColumns + ", token_sha256 FROM users WHERE token_sha256 = ? AND revoked_unix_ms = 0").c_str());
  q.bind(1, digest);
  if (!q.step() || !sameDigest(q.text(4), digest)) return std::nullopt;
  return readUser(q);
}

std::optional<User> UserTable::byName(const std::string& name) {
  std::lock_guard lock(mutex_);
  Stmt q(db_, (std::string("SELECT ") + kUserColumns + " FROM users WHERE name = ? AND revoked_unix_ms = 0").c_str());
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return readUser(q);
}

bool UserTable::empty() {
  std::lock_guard lock(mutex_);
  return sqlite::integerOf(db_, "SELECT count(*) FROM users") == 0;
}

}  // namespace wheelset::server

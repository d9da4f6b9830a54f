#pragma once
// The users of a server: names with a role and a bearer token, in the job store's `users` table
// (schema version 3, job_store.hpp). Only the token's SHA-256 is stored: tokens are 32 random
// bytes (getrandom), so a fast hash is right (nothing to brute-force), and a stolen store yields
// no usable token. Managed by `wheelset-server users add|list|revoke` (users_command.cpp) while a
// server may be running: the table is read and written through a connection of its own, without
// the store's lock (store_lock.hpp): that lock keeps a second *server* off the store, and SQLite
// (WAL, busy timeout) serialises this connection's writes with the server's. The server looks the
// caller up on every call (authorisation.hpp), so an added or revoked user counts from the next call.

#include <sqlite3.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::server {

/// In increasing order of what they may do (authorisation.hpp has the table of RPCs).
enum class Role { kViewer = 1, kSubmitter = 2, kAdmin = 3 };

const char* roleName(Role r);
/// "viewer", "submitter" or "admin"; std::nullopt for anything else.
std::optional<Role> parseRole(std::string_view text);

struct User {
  std::string name;
  Role role = Role::kViewer;
  std::int64_t created_unix_ms = 0;
  std::int64_t revoked_unix_ms = 0;  // 0 = active
};

/// Names: [A-Za-z0-9._@-], 1 to kMaxUserNameChars (also a certificate's common name, so e-mail
/// addresses fit). ValidationError naming the field "name", the value and the rule otherwise.
inline constexpr std::size_t kMaxUserNameChars = 64;
void validateUserName(const std::string& name);

/// Bytes of randomness in a token (256 bits: beyond guessing, so one fast hash suffices).
inline constexpr std::size_t kTokenRandomBytes = 32;
inline constexpr std::string_view kTokenPrefix = "wst_";  // recognisable in a leaked file or log
/// "wst_" + 64 lower-case hex digits from getrandom(2).
std::string newToken();
/// SHA-256 of `text`, 64 lower-case hex digits (OpenSSL libcrypto).
std::string sha256Hex(std::string_view text);
/// Equal strings, in time independent of where they differ (CRYPTO_memcmp).
bool sameDigest(std::string_view a, std::string_view b);

/// The users table of one store, through a connection of its own (thread-safe: one mutex).
class UserTable {
 public:
  /// Opens the store at `path`, which must exist with schema version 3 (the server creates or
  /// migrates it; users_command.cpp does so when no server holds it). std::runtime_error naming
  /// the file otherwise.
  explicit UserTable(const std::string& path);
  ~UserTable();
  UserTable(const UserTable&) = delete;
  UserTable& operator=(const UserTable&) = delete;

  /// Adds `name` with `role` and returns its new token (the only time it exists in clear).
  /// ValidationError for a bad name; std::runtime_error when an active user has that name. A
  /// revoked name may be added again (a new token; the old one stays dead).
  std::string add(const std::string& name, Role role);
  /// Revokes `name` (its token stops working from the next call). std::runtime_error for a
  /// name that is unknown or already revoked.
  void revoke(const std::string& name);
  /// Every user, revoked ones included, by name.
  std::vector<User> list();
  /// The active user whose token this is.
  std::optional<User> byToken(std::string_view token);
  /// The active user of that name (a client certificate's common name).
  std::optional<User> byName(const std::string& name);
  /// No user was ever added: the server is open (authorisation.hpp).
  bool empty();

 private:
  std::string path_;
  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

}  // namespace wheelset::server

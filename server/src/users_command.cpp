// `wheelset-server users add|list|revoke`: the users of a job store (users.hpp). Runs beside a
// server on the same store: it writes the users table through a connection of its own, not under
// the store's lock (that lock keeps a second server off the store; SQLite orders the writes), and
// the server looks users up on every call, so a change counts from the server's next call.
#include "users_command.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "job_store.hpp"
#include "log.hpp"
#include "users.hpp"

namespace wheelset::server {

namespace {

const char* kUsersUsage =
    "usage: wheelset-server users add NAME --role viewer|submitter|admin --store FILE [--token-out FILE]\n"
    "       wheelset-server users list --store FILE\n"
    "       wheelset-server users revoke NAME --store FILE\n"
    "\n"
    "The users of a job store; callers send their token as metadata 'authorization: Bearer <token>'\n"
    "(the CLI: --token-file FILE), or, under mutual TLS, a client certificate whose subject common name\n"
    "is the user's NAME. While a store has no users at all its server is open: every call is an admin.\n"
    "Roles: viewer reads and watches (GetModelInfo, GetJob, ListJobs, WatchJob, GetJobResult);\n"
    "submitter also computes (Evaluate, the analyses), starts and re-runs jobs and cancels its own;\n"
    "admin may do everything, delete jobs and cancel anyone's.\n"
    "\n"
    "  add NAME          a new user (NAME: 1-64 of A-Z a-z 0-9 . _ @ -); prints its token once on\n"
    "                    stdout (\"wst_\" + 64 hex digits; only its SHA-256 is stored). A revoked NAME\n"
    "                    may be added again, with a new token\n"
    "    --role ROLE     viewer, submitter or admin\n"
    "    --token-out FILE  write the token to FILE (created with mode 0600) instead of stdout\n"
    "  list              name, role, created and revoked times (UTC); never a token or its hash\n"
    "  revoke NAME       the token stops working from the server's next call; a WatchJob stream ends\n"
    "                    within 250 ms (a GetJobResult stream already open runs to its end)\n"
    "  --store FILE      the server's job store (`add` creates it when absent). A running server may\n"
    "                    hold it: these commands do not need the server's lock\n"
    "  --help            this text\n";

int usage(const std::string& message) {
  std::cerr << "wheelset-server users: " << message << "\n\n" << kUsersUsage;
  return 2;
}

std::string utc(std::int64_t unix_ms) {
  if (unix_ms == 0) return "-";
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The users table of `path`, migrating (or, for `add`, creating) the store when it is not at
// this server's schema version: that needs the store's lock, so it fails while a server of an
// older version holds the store (a server of this version has migrated it already).
std::unique_ptr<UserTable> openUsers(const std::string& path, bool create) {
  if (!create && !std::filesystem::exists(path)) throw std::runtime_error("no job store '" + path + "'");
  try {
    return std::make_unique<UserTable>(path);
  } catch (const std::exception&) {
    // not there yet, or an older schema: set up below
  }
  StoreOptions keep_all;  // opening must not evict a cache entry the server keeps under a larger bound
  keep_all.cache_entries = std::numeric_limits<std::int64_t>::max();
  try {
    JobStore store(path, keep_all);
  } catch (const StoreLockedError& e) {
    throw std::runtime_error(std::string(e.what()) + "; that server does not use schema version " +
                             std::to_string(JobStore::kSchemaVersion) + ": stop it first, or upgrade it");
  }
  return std::make_unique<UserTable>(path);
}

// The file for --token-out, opened before the user exists so that a bad path adds no user. A new
// file only (O_EXCL): an existing one may be another user's, or open elsewhere, and would then
// hand them the token whatever its mode is made.
int openTokenFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0)
    throw std::runtime_error("--token-out '" + path + "': " + std::strerror(errno) +
                             (errno == EEXIST ? " (the token goes to a new file only: remove it or name another)" : ""));
  return fd;
}

void writeToken(int fd, const std::string& path, const std::string& token) {
  const std::string line = token + "\n";
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int err = errno;
  if (::close(fd) != 0 || !ok)
    throw std::runtime_error("--token-out '" + path + "': cannot write the token: " + std::strerror(err));
}

}  // namespace

int usersCommand(int argc, char** argv) {
  setLogEnabled(false);  // a migration's log line is for servers; this prints its own messages
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << kUsersUsage;
      return 0;
    }
  if (args.empty()) return usage("a subcommand is required: add, list or revoke");
  const std::string sub = args[0];
  if (sub != "add" && sub != "list" && sub != "revoke")
    return usage("unknown subcommand '" + sub + "'; the subcommands are add, list and revoke");
  std::string name, store, role_text, token_out;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size() || args[i + 1].empty()) return false;
      *out = args[++i];
      return true;
    };
    if (a == "--store") {
      if (!value(&store)) return usage("--store needs a file");
    } else if (a == "--role" && sub == "add") {
      if (!value(&role_text)) return usage("--role needs viewer, submitter or admin");
    } else if (a == "--token-out" && sub == "add") {
      if (!value(&token_out)) return usage("--token-out needs a file");
    } else if (a.rfind("--", 0) != 0 && name.empty() && sub != "list") {
      name = a;
    } else {
      return usage("unexpected argument '" + a + "' for 'users " + sub + "'");
    }
  }
  if (store.empty()) return usage("--store FILE is required");
  if (sub != "list" && name.empty()) return usage("'users " + sub + "' needs a NAME");
  const auto role = parseRole(role_text);
  if (sub == "add") {
    try {
      validateUserName(name);
    } catch (const std::exception& e) {
      return usage(e.what());
    }
    if (!role) return usage("--role is viewer, submitter or admin, got '" + role_text + "'");
  }
  try {
    if (sub == "add") {
      const auto users = openUsers(store, true);
      const int fd = token_out.empty() ? -1 : openTokenFile(token_out);
      std::string token;
      try {
        token = users->add(name, *role);
      } catch (...) {
        if (fd >= 0) ::close(fd);
        throw;
      }
      if (fd < 0) {
        std::cout << token << "\n";
        std::cerr << "added user '" << name << "' (role " << roleName(*role)
                  << "); the token above is shown once: only its SHA-256 is stored\n";
      } else {
        writeToken(fd, token_out, token);
        std::cout << "added user '" << name << "' (role " << roleName(*role) << "); its token is in '" << token_out
                  << "' (mode 0600)\n";
      }
    } else if (sub == "list") {
      const auto users = openUsers(store, false);
      std::cout << "name\trole\tcreated\trevoked\n";
      for (const User& u : users->list())
        std::cout << u.name << "\t" << roleName(u.role) << "\t" << utc(u.created_unix_ms) << "\t"
                  << utc(u.revoked_unix_ms) << "\n";
    } else {
      openUsers(store, false)->revoke(name);
      std::cout << "revoked user '" << name << "'\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "wheelset-server users " << sub << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace wheelset::server

#pragma once
// `wheelset-server users add|list|revoke ...` (users_command.cpp): the users of a job store.

namespace wheelset::server {

/// argv[0] is "users"; returns the process's exit code (0, 1 for a failure, 2 for a usage error).
int usersCommand(int argc, char** argv);

}  // namespace wheelset::server

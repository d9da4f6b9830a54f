#include "helper_program.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#ifndef WHEELSET_BIN_TO_LIBEXEC
#error "WHEELSET_BIN_TO_LIBEXEC (the relative path bindir -> libexecdir) is set by clients/cli/CMakeLists.txt"
#endif

namespace wheelset::cli {

namespace {

// The running executable's directory (/proc/self/exe, not argv[0]: a program run through PATH
// or a symbolic link still finds the helpers installed with it).
std::filesystem::path ownDirectory() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot read /proc/self/exe: " + ec.message());
  return self.parent_path();
}

bool isExecutable(const std::filesystem::path& p) { return ::access(p.c_str(), X_OK) == 0; }

}  // namespace

std::string helperProgram(const std::string& name) {
  const std::filesystem::path dir = ownDirectory();
  const std::filesystem::path build_tree = dir / name;
  if (isExecutable(build_tree)) return build_tree.string();
  const std::filesystem::path installed = (dir / WHEELSET_BIN_TO_LIBEXEC / "wheelset" / name).lexically_normal();
  if (isExecutable(installed)) return installed.string();
  throw std::runtime_error("the helper program " + name + " is missing: neither " + build_tree.string() + " nor " +
                           installed.string() + " is an executable (reinstall wheelset)");
}

void execHelper(const std::string& name, const std::vector<std::string>& args) {
  const std::string path = helperProgram(name);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(path.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(path.c_str(), argv.data());
  throw std::runtime_error("cannot run " + path + ": " + std::strerror(errno));
}

}  // namespace wheelset::cli

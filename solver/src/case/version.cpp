#include "wheelset/case/version.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "wheelset_build_info.hpp"  // configured by solver/CMakeLists.txt into the build tree

namespace wheelset {

namespace detail {
// SHA-256 (hex) of the model's sources and data, generated at build time (solver/model_hash.cmake).
const char* modelSourceHash();
}  // namespace detail

namespace {
// Hex digits of the model hash in modelVersion(): 48 bits, so that two models agree by chance
// with probability 2^-48 per pair, while the version stays short enough to read.
constexpr std::size_t kModelHashDigits = 12;
}  // namespace

const std::string& projectVersion() {
  static const std::string v = WHEELSET_PROJECT_VERSION;
  return v;
}

const std::string& gitRevision() {
  static const std::string v = WHEELSET_GIT_REVISION;
  return v;
}

const std::string& modelVersion() {
  static const std::string v =
      "wheelset-solver " + projectVersion() + "+" + std::string(detail::modelSourceHash()).substr(0, kModelHashDigits);
  return v;
}

std::vector<LibraryVersion> solverLibraries() {
  const auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {{"Eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"nlohmann-json", dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)}};
}

std::string versionText(std::string_view program, const std::vector<LibraryVersion>& libraries) {
  std::string t(program);
  t += ' ' + projectVersion() + '\n';
  t += "git revision: " + gitRevision() + '\n';
  t += "model: " + modelVersion() + '\n';
  t += "libraries:";
  std::vector<LibraryVersion> all = solverLibraries();
  all.insert(all.end(), libraries.begin(), libraries.end());
  for (std::size_t i = 0; i < all.size(); ++i) t += (i ? ", " : " ") + all[i].name + ' ' + all[i].version;
  t += '\n';
  return t;
}

}  // namespace wheelset

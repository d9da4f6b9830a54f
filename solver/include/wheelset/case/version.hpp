#pragma once
// What a program was built from, for every program's `--version`: the project's version (CMake
// project(VERSION)), the source's git revision at configure time, the model version (part of
// every evaluation-cache key and result, so a new model never reuses an old one's results) and
// the libraries the program links. versionText() is the one place that text is built.

#include <string>
#include <string_view>
#include <vector>

namespace wheelset {

/// The project's version, e.g. "0.2.0".
const std::string& projectVersion();
/// `git describe --always --dirty` of the source when the program was built; "unknown" when
/// the source had no .git (a tarball) or git failed.
const std::string& gitRevision();
/// The model's version, "wheelset-solver <project version>+<first 12 hex digits of the model hash>":
/// the hash is SHA-256 over every file of the solver's sources and embedded data at build time
/// (solver/model_hash.cmake), so that any change to the model changes it and cached evaluations
/// of the old model are never reused.
const std::string& modelVersion();

/// A library a program links and the version it was built against.
struct LibraryVersion {
  std::string name;     // e.g. "Eigen"
  std::string version;  // e.g. "3.4.0"
};
/// The solver's own (header-only) libraries, which every program has: Eigen and nlohmann-json.
std::vector<LibraryVersion> solverLibraries();

/// The `--version` text of `program`: its name and the project version, the git revision, the
/// model version, and the solver's libraries followed by `libraries` (what else the program
/// links), one per line.
std::string versionText(std::string_view program, const std::vector<LibraryVersion>& libraries);

}  // namespace wheelset

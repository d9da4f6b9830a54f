#include "common.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::string outputFile(const Args& a, const std::string& name) {
  const std::filesystem::path dir = a.text("out-dir", ".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ValidationError("--out-dir", "'" + dir.string() + "'", "--out-dir can be created");
  return (dir / name).string();
}

}  // namespace wheelset::cli

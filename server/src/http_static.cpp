#include "http_static.hpp"

#include <map>

#include "worker_process.hpp"

namespace wheelset::server {

namespace {
constexpr std::string_view kIndex = "/index.html";
// Relative to the executable's directory (bindir): GNUInstallDirs' datadir beside bindir.
constexpr const char* kInstalledDashboard = "../share/wheelset/dashboard";
}  // namespace

std::optional<std::filesystem::path> staticFile(const std::filesystem::path& root, std::string_view url_path) {
  if (url_path.empty() || url_path.front() != '/') return std::nullopt;
  if (url_path == "/") url_path = kIndex;
  if (url_path.find('\0') != std::string_view::npos || url_path.find('\\') != std::string_view::npos) return std::nullopt;
  std::filesystem::path relative;
  std::size_t start = 1;
  while (start <= url_path.size()) {
    const auto end = std::min(url_path.find('/', start), url_path.size());
    const std::string_view segment = url_path.substr(start, end - start);
    if (segment.empty() || segment == "." || segment == "..") return std::nullopt;
    relative /= std::string(segment);
    start = end + 1;
  }
  std::error_code ec;
  const auto base = std::filesystem::canonical(root, ec);
  if (ec) return std::nullopt;
  const auto file = std::filesystem::canonical(base / relative, ec);  // every symbolic link resolved
  if (ec || !std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  const auto inside = file.lexically_relative(base);
  if (inside.empty() || *inside.begin() == "..") return std::nullopt;
  return file;
}

std::string contentTypeOf(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},  // ES modules need a JavaScript type
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".woff2", "font/woff2"},
  };
  const auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

namespace {
std::string installedDashboardDir() {
  return (std::filesystem::path(ownExecutableDir()) / kInstalledDashboard).lexically_normal().string();
}
}  // namespace

std::string defaultDashboardDir() {
  const std::string installed = installedDashboardDir();
  std::error_code ec;
  if (std::filesystem::is_directory(installed, ec)) return installed;
  return WHEELSET_BUILD_DASHBOARD_DIR;
}

std::string defaultDashboardPlaces() { return installedDashboardDir() + ", then " + WHEELSET_BUILD_DASHBOARD_DIR; }

}  // namespace wheelset::server

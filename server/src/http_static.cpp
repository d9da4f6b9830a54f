#include "http_static.hpp"

#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>

#include "worker_process.hpp"
// After the Eigen headers worker_process.hpp brings: httplib.h includes <resolv.h>, whose macro
// `_res` (*__res_state()) rewrites a parameter name of Eigen's product kernels included after it.
#include "http_body.hpp"

namespace wheelset::server {

namespace {
constexpr std::string_view kIndex = "/index.html";
// Relative to the executable's directory (bindir): GNUInstallDirs' datadir beside bindir.
constexpr const char* kInstalledDashboard = "../share/wheelset/dashboard";
// Static files are compressed once, at zlib's smallest: the 1.1 MB ECharts bundle in ~0.1 s.
constexpr int kStaticGzipLevel = 9;
// The site is ~1.5 MB; a directory of far more is not cached whole (the cache starts over).
constexpr std::size_t kMaxCachedStaticBytes = 64u << 20;

struct CachedFile {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type modified{};
  StaticContent content;
};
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

StaticContent staticContent(const std::filesystem::path& file) {
  static std::mutex mutex;
  static std::map<std::string, CachedFile> cache;
  static std::size_t cached_bytes = 0;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  const auto modified = std::filesystem::last_write_time(file, ec);
  if (ec) throw std::runtime_error("cannot read " + file.string() + ": " + ec.message());
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(file.string());
    if (it != cache.end() && it->second.size == size && it->second.modified == modified) return it->second.content;
  }
  std::ifstream in(file, std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw std::runtime_error("cannot read " + file.string());
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(modified.time_since_epoch()).count();
  StaticContent content{makeBody(std::move(raw), contentTypeOf(file), kStaticGzipLevel),
                        "W/\"" + std::to_string(size) + "-" + std::to_string(static_cast<std::uint64_t>(ns)) + "\""};
  const std::lock_guard<std::mutex> lock(mutex);
  if (cached_bytes + size > kMaxCachedStaticBytes) {
    cache.clear();
    cached_bytes = 0;
  }
  auto& slot = cache[file.string()];
  cached_bytes = cached_bytes - slot.size + size;  // slot.size: 0 for a new entry
  slot = CachedFile{size, modified, content};
  return content;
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

#pragma once
// The dashboard's static files (http_gateway.hpp): only files under the dashboard directory, no
// ".." segment, no symbolic link leading out of it; content types by extension.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace wheelset::server {

struct Body;

/// The file `url_path` (already percent-decoded, "/" = "/index.html") names under `root`, or
/// std::nullopt: a ".." or empty-name segment, a NUL or backslash, a path that leaves `root`
/// once its symbolic links are resolved, or no regular file there.
std::optional<std::filesystem::path> staticFile(const std::filesystem::path& root, std::string_view url_path);

/// A static file's body (gzip'd once, http_body.hpp) and its weak ETag W/"<size>-<mtime ns>",
/// cached in memory while the file's size and modification time stay the same.
struct StaticContent {
  std::shared_ptr<const Body> body;
  std::string etag;
};
/// Throws std::runtime_error when the file cannot be read.
StaticContent staticContent(const std::filesystem::path& file);

/// The Content-Type of a file by its extension (application/octet-stream when unknown).
std::string contentTypeOf(const std::filesystem::path& file);

/// Where the dashboard is when --dashboard-dir is not given: the installed
/// <exe>/../share/wheelset/dashboard when it exists, else the build tree's site directory.
std::string defaultDashboardDir();
/// The places defaultDashboardDir() looks, in order, for a message saying where the files were sought.
std::string defaultDashboardPlaces();

}  // namespace wheelset::server

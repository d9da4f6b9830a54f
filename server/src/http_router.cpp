#include "http_router.hpp"

#include <algorithm>

namespace wheelset::server {

void Router::add(const std::string& method, const std::string& pattern, RouteHandler handler) {
  routes_.push_back(Route{method, std::regex(pattern), std::move(handler)});
}

Router::Found Router::find(const std::string& method, const std::string& path) const {
  const std::string& wanted = method == "HEAD" ? std::string("GET") : method;
  Found found;
  for (const Route& r : routes_) {
    std::smatch groups;
    if (!std::regex_match(path, groups, r.pattern)) continue;
    if (std::find(found.allowed.begin(), found.allowed.end(), r.method) == found.allowed.end())
      found.allowed.push_back(r.method);
    if (!found.handler && r.method == wanted) {
      found.handler = &r.handler;
      found.groups = std::move(groups);
    }
  }
  return found;
}

}  // namespace wheelset::server

#pragma once
// The JSON API's routes (http_gateway.hpp): method + path pattern -> handler. A path no route
// matches is 404; a path some route matches under another method is 405 with the methods that
// do (the `Allow` header). HEAD is served by GET's route.

#include <httplib.h>

#include <functional>
#include <regex>
#include <string>
#include <vector>

namespace wheelset::server {

using RouteHandler = std::function<void(const httplib::Request&, httplib::Response&, const std::smatch&)>;

class Router {
 public:
  /// `pattern`: an ECMAScript regular expression matching the whole path; its groups reach the handler.
  void add(const std::string& method, const std::string& pattern, RouteHandler handler);

  struct Found {
    const RouteHandler* handler = nullptr;  // nullptr: none for this method
    std::smatch groups;
    std::vector<std::string> allowed;  // the methods of the routes matching the path
  };
  /// The route for `method` and `path` (a string that outlives `groups`).
  Found find(const std::string& method, const std::string& path) const;

 private:
  struct Route {
    std::string method;
    std::regex pattern;
    RouteHandler handler;
  };
  std::vector<Route> routes_;
};

}  // namespace wheelset::server

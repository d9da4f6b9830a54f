#include "server_config.hpp"

#include <fstream>
#include <map>
#include <sstream>

namespace wheelset::server {

namespace {

constexpr const char* kConfigFlag = "--config";
// The rule a bad line breaks, quoted in every error about a line's form.
constexpr const char* kLineRule = "a line is `name = value` or a bare `name`, name a long option without \"--\"";

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

const OptionSpec* findOption(const std::vector<OptionSpec>& options, const std::string& name) {
  for (const auto& o : options)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace

std::vector<Argument> parseConfigText(const std::string& text, const std::string& file,
                                      const std::vector<OptionSpec>& options) {
  std::vector<Argument> out;
  std::map<std::string, int> first_line;  // name -> the line that gave it
  std::istringstream in(text);
  std::string raw;
  for (int line_number = 1; std::getline(in, raw); ++line_number) {
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const std::string at = file + ":" + std::to_string(line_number);
    const auto eq = line.find('=');
    const std::string name = trim(line.substr(0, eq));
    const bool has_value = eq != std::string::npos;
    const std::string value = has_value ? trim(line.substr(eq + 1)) : "";
    auto fail = [&](const std::string& what) { throw ConfigError(at + ": " + what); };
    if (name.empty()) fail("no name before '=' (" + std::string(kLineRule) + ")");
    if (name.rfind("-", 0) == 0) fail("'" + name + "': write the name without \"--\" (" + kLineRule + ")");
    if (name == "config") fail("'config': a config file cannot name another one");
    const OptionSpec* spec = findOption(options, name);
    if (!spec) fail("unknown name '" + name + "' (the names are wheelset-server's long options; see --help)");
    if (spec->takes_value && value.empty())
      fail("'" + name + "' needs a value (" + name + " = VALUE)");
    if (!spec->takes_value && has_value)
      fail("'" + name + "' is a flag without a value: write the bare name, got '" + line + "'");
    const auto [seen, inserted] = first_line.emplace(name, line_number);
    if (!inserted) fail("'" + name + "' given twice (first at line " + std::to_string(seen->second) + ")");
    out.push_back({"--" + name, at});
    if (spec->takes_value) out.push_back({value, at});
  }
  return out;
}

std::vector<Argument> expandConfig(const std::vector<std::string>& command_line,
                                   const std::vector<OptionSpec>& options) {
  std::vector<Argument> file_args, rest;
  bool have_config = false;
  for (std::size_t i = 0; i < command_line.size(); ++i) {
    if (command_line[i] != kConfigFlag) {
      rest.push_back({command_line[i], ""});
      continue;
    }
    if (i + 1 >= command_line.size() || command_line[i + 1].empty())
      throw ConfigError("--config needs a file (lines `name = value`)");
    const std::string file = command_line[++i];
    if (have_config) throw ConfigError("--config given twice (one file; the command line overrides it), got '" + file + "'");
    have_config = true;
    std::ifstream in(file);
    if (!in) throw ConfigError("--config '" + file + "': cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    file_args = parseConfigText(text.str(), file, options);
  }
  file_args.insert(file_args.end(), rest.begin(), rest.end());
  return file_args;
}

}  // namespace wheelset::server

#include "args.hpp"

#include <cmath>
#include <cstdlib>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& options,
           const std::set<std::string>& flags, const std::set<std::string>& repeatable) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0) throw ValidationError("argument", "'" + a + "'", "arguments are --options");
    const std::string name = a.substr(2);
    if (flags.count(name)) {
      flags_.insert(name);
    } else if (options.count(name) || repeatable.count(name)) {
      if (i + 1 >= argv.size()) throw ValidationError("--" + name, "(missing)", "--" + name + " takes a value");
      if (values_.count(name) && !repeatable.count(name))
        throw ValidationError("--" + name, "'" + argv[i + 1] + "'", "--" + name + " is given at most once");
      values_[name] = argv[++i];
      all_[name].push_back(values_[name]);
    } else {
      std::string known;
      for (const auto& o : options) known += " --" + o;
      for (const auto& o : repeatable)
        if (!options.count(o)) known += " --" + o;
      for (const auto& f : flags) known += " --" + f;
      throw ValidationError("option", "'" + a + "'", "option is one of" + known);
    }
  }
}

std::string Args::text(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : parseNumber(it->second, "--" + name);
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = all_.find(name);
  return it == all_.end() ? std::vector<std::string>{} : it->second;
}

int Args::integer(const std::string& name, int fallback) const {
  // Within +-1e9: any option's integer (counts, seeds, points) is far smaller.
  constexpr long long kLimit = 1000000000;
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : static_cast<int>(parseInteger(it->second, "--" + name, -kLimit, kLimit));
}

}  // namespace wheelset::cli

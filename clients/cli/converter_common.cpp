#include "converter_common.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

void refuseOptions(const std::vector<std::string>& argv, const std::vector<std::string>& options,
                   const std::string& rule) {
  for (std::size_t k = 0; k < argv.size(); ++k)
    for (const std::string& o : options)
      if (argv[k] == o) throw ValidationError(o, k + 1 < argv.size() ? "'" + argv[k + 1] + "'" : "(missing)", rule);
}

void refuseOperatingPointOptions(const std::vector<std::string>& argv, const std::string& command,
                                 const std::string& own) {
  refuseOptions(argv, {"--speed", "--creepage-ratio", "--operating-point"},
                command + " takes its speeds from " + own + ", not from one operating point");
}

}  // namespace wheelset::cli

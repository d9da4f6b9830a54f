#include "local_budget.hpp"

#include "option_names.hpp"

namespace wheelset::cli {

namespace {

// "case.duration_s or case.time_step_s" -> "--duration or --time-step": each field the driver
// names, as the option that sets it where there is one.
std::string asOptions(const std::string& driver) {
  std::string out;
  std::size_t at = 0;
  while (at < driver.size()) {
    std::size_t end = driver.find(' ', at);
    if (end == std::string::npos) end = driver.size();
    const std::string word = driver.substr(at, end - at);
    const std::string option = optionForField(word);
    out += option.empty() ? word : option;
    if (end < driver.size()) out += ' ';
    at = end + 1;
  }
  return out;
}

}  // namespace

void checkLocalBudget(WorkEstimate e, const std::string& work) {
  e.driver = asOptions(e.driver);
  checkBudget(e, localLimits(), work);
}

}  // namespace wheelset::cli

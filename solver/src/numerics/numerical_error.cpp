#include "wheelset/numerics/numerical_error.hpp"

#include <cmath>
#include <utility>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

NumericalError::NumericalError(std::string failed, std::string why)
    : NumericalError(std::move(failed), std::move(why), std::nullopt, std::nullopt) {}

NumericalError::NumericalError(std::string failed, std::string why, std::optional<double> tolerance,
                               std::optional<int> iterations)
    : std::runtime_error(""),
      failed_(std::move(failed)),
      why_(std::move(why)),
      tolerance_(tolerance),
      iterations_(iterations) {
  compose();
}

void NumericalError::addContext(const std::string& context) {
  if (!context_.empty() || context.empty()) return;
  context_ = context;
  compose();
}

void NumericalError::compose() {
  message_ = std::string(kNumericalErrorPrefix) + ": " + failed_ + (why_.empty() ? "" : " " + why_);
  if (!context_.empty()) message_ += " (" + context_ + ")";
}

void requireFiniteResult(std::string_view what, double value, std::string_view where) {
  if (!std::isfinite(value))
    throw NumericalError(std::string(what) + " " + std::string(where),
                         "= " + formatValue(value) + ": not finite (the inputs lie outside the model's numerical range)");
}

}  // namespace wheelset

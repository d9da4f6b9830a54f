#pragma once
// Numerical failures: the inputs were valid, but the model could not solve the case — a result
// that is not finite, a root bracket without a sign change, a mode that does not exist at this
// operating point, a decomposition or an iteration that failed (ConvergenceError,
// scalar_root.hpp, is the iteration kind). Not a ValidationError: no value the user gave breaks
// a stated rule, so a front-end says "the model could not solve this case" (the CLI exits 1, the
// service answers FAILED_PRECONDITION) instead of "invalid input".

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wheelset {

/// Every NumericalError's message starts with this, so a client can tell it from other errors
/// that share its status code.
inline constexpr std::string_view kNumericalErrorPrefix = "The model could not solve this case";

class NumericalError : public std::runtime_error {
 public:
  /// failed: what was computed ("torsion_frequency_hz", "eigenvalues of the linearised drive");
  /// why: how it failed ("= nan (not finite)", "Eigen's QR iteration did not converge").
  NumericalError(std::string failed, std::string why);
  const char* what() const noexcept override { return message_.c_str(); }
  const std::string& failed() const { return failed_; }
  const std::string& why() const { return why_; }
  /// The case it happened in, "" when not known (a model called outside a case).
  const std::string& context() const { return context_; }
  /// Set by an iteration that has them (ConvergenceError).
  const std::optional<double>& tolerance() const { return tolerance_; }
  const std::optional<int>& iterations() const { return iterations_; }
  /// Adds the case the failure happened in; the first context given is kept. A rethrow keeps
  /// the error's type: `catch (NumericalError& e) { e.addContext(...); throw; }`.
  void addContext(const std::string& context);

 protected:
  NumericalError(std::string failed, std::string why, std::optional<double> tolerance, std::optional<int> iterations);

 private:
  void compose();
  std::string failed_, why_, context_, message_;
  std::optional<double> tolerance_;
  std::optional<int> iterations_;
};

/// A computed result must be finite: inputs inside their domains can still lie outside a
/// model's numerical range. Throws NumericalError naming what was computed and where.
void requireFiniteResult(std::string_view what, double value, std::string_view where);

}  // namespace wheelset

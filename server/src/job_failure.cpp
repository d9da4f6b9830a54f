#include "job_failure.hpp"

#include <new>
#include <stdexcept>

#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

std::string outOfMemoryMessage(std::uint64_t memory_limit_bytes) {
  constexpr double kMb = 1e6;
  if (memory_limit_bytes == 0) return "out of memory: the job needed more memory than the machine had";
  return "out of memory: the job needed more than its limit of " +
         std::to_string(static_cast<long long>(static_cast<double>(memory_limit_bytes) / kMb)) + " MB";
}

Failure currentJobFailure(std::uint64_t memory_limit_bytes) {
  try {
    throw;
  } catch (const CancelledError& e) {
    return {FailureClass::kCancelled, e.what()};
  } catch (const ValidationError& e) {
    return {FailureClass::kValidation, e.what()};
  } catch (const NumericalError& e) {  // ConvergenceError too: "The model could not solve this case: ..."
    return {FailureClass::kNumerical, e.what()};
  } catch (const std::bad_alloc&) {
    return {FailureClass::kOutOfMemory, outOfMemoryMessage(memory_limit_bytes)};
  } catch (const std::exception& e) {
    return {FailureClass::kInternal, e.what()};
  } catch (...) {
    return {FailureClass::kInternal, "unknown exception"};
  }
}

}  // namespace wheelset::server

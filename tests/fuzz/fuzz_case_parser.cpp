// Fuzz target: the analysis case's JSON reader, AnalysisCase::fromJsonText (what `wheelset
// --case FILE` runs: JSON parse, fromJson, validate). Any bytes are either rejected with a
// ValidationError or accepted as a valid case that round-trips (fuzz_checks.hpp); any other
// exception, a sanitizer report or a failed check is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wheelset;
  try {
    fuzz::checkAcceptedCase(AnalysisCase::fromJsonText(std::string_view(reinterpret_cast<const char*>(data), size)));
  } catch (const ValidationError& e) {
    fuzz::checkRejection(e);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("the case reader threw something other than ValidationError: ") + e.what());
  }
  return 0;
}

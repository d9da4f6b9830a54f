#pragma once
// The request messages the request-validation target reads: its first input byte picks one
// (modulo the count), the rest is that message in protobuf wire format. Shared with the seed
// writer so that the corpus files use the same layout.
#include <string_view>
#include <vector>

namespace wheelset::fuzz {

enum class RequestKind {
  kEvaluate, kBatchEvaluate, kStartStudy, kStartOptimisation, kStartForced, kStartAnalysis, kCount
};

/// The top-level fields of each message: an error must name one of them.
inline std::vector<std::string_view> requestFields(RequestKind k) {
  switch (k) {
    case RequestKind::kEvaluate:
    case RequestKind::kStartForced: return {"case", "outputs"};
    case RequestKind::kBatchEvaluate: return {"cases", "outputs"};
    case RequestKind::kStartStudy: return {"base_case", "variables", "outputs", "design", "samples", "seed"};
    case RequestKind::kStartAnalysis: return {"analysis", "request"};
    default:
      return {"variables", "scenarios", "reference_case_changes", "objective", "aggregation", "constraints",
              "max_iterations", "tolerance", "starts", "seed", "time_recheck"};
  }
}

}  // namespace wheelset::fuzz

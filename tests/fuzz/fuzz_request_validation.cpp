// Fuzz target: the server's validation at the boundary (server/src/translate.hpp), without the
// physics. Input: one byte choosing the request message (request_kinds.hpp), then its bytes.
// Bytes protobuf cannot parse are refused by gRPC before the service sees them; a parsed request
// is either rejected with a ValidationError naming a field of that message, or accepted as
// library inputs that are valid, finite and round-trip (fuzz_checks.hpp).
#include <cstddef>
#include <cstdint>

#include "analysis_translate.hpp"
#include "fuzz_checks.hpp"
#include "request_kinds.hpp"
#include "translate.hpp"

namespace {

using namespace wheelset;
using fuzz::RequestKind;

template <typename M>
bool parse(M& m, const std::uint8_t* data, std::size_t size) {
  return m.ParseFromArray(data, static_cast<int>(size));
}

void translate(RequestKind kind, const std::uint8_t* data, std::size_t size) {
  switch (kind) {
    case RequestKind::kEvaluate: {
      v1::EvaluateRequest r;
      if (!parse(r, data, size)) return;
      fuzz::checkAcceptedCase(server::toEvaluation(r).analysis_case);
      return;
    }
    case RequestKind::kBatchEvaluate: {
      v1::BatchEvaluateRequest r;
      if (!parse(r, data, size)) return;
      for (const auto& c : server::toBatch(r).cases) fuzz::checkAcceptedCase(c);
      return;
    }
    case RequestKind::kStartStudy: {
      v1::StartStudyRequest r;
      if (!parse(r, data, size)) return;
      const optimiser::StudySpec s = server::toStudySpec(r);
      fuzz::checkAcceptedCase(s.base);
      return;
    }
    case RequestKind::kStartOptimisation: {
      v1::StartOptimisationRequest r;
      if (!parse(r, data, size)) return;
      const optimiser::DesignProblem p = server::toDesignProblem(r);
      (void)server::toDesignOptions(r);
      for (const auto& s : p.scenarios) fuzz::checkAcceptedCase(s.analysis_case);
      return;
    }
    case RequestKind::kStartForced: {
      v1::StartForcedRequest r;
      if (!parse(r, data, size)) return;
      fuzz::checkAcceptedCase(server::toForcedSpec(r).analysis_case);
      return;
    }
    default: {  // StartAnalysis: also the unary analysis RPCs' AnalysisRequest, of any kind
      v1::StartAnalysisRequest r;
      if (!parse(r, data, size)) return;
      fuzz::checkAcceptedCase(server::toAnalysis(r).analysis_case);
      return;
    }
  }
}

// "scenarios[2].case.pads" -> "scenarios".
std::string_view root(const std::string& field) { return std::string_view(field).substr(0, field.find_first_of(".[")); }

}  // namespace

// Strings that are not UTF-8 fail to parse, as on the wire; protobuf's log line for each is noise.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind = static_cast<RequestKind>(data[0] % static_cast<int>(RequestKind::kCount));
  try {
    translate(kind, data + 1, size - 1);
  } catch (const ValidationError& e) {
    fuzz::checkRejection(e);
    bool named = false;
    for (std::string_view f : fuzz::requestFields(kind)) named = named || root(e.field()) == f;
    fuzz::check(named, std::string("a ValidationError naming no field of the request: ") + e.what());
  } catch (const std::exception& e) {
    fuzz::fail(std::string("validation threw something other than ValidationError: ") + e.what());
  }
  return 0;
}

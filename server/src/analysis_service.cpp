// The quick analysis RPCs of WheelsetService (service.hpp): each one analysis of one case by the
// library's runAnalysis, on the RPC thread like Evaluate, its deadline checked before and after.
#include "analysis_translate.hpp"
#include "report_message.hpp"
#include "rpc_error.hpp"
#include "service.hpp"
#include "translate.hpp"

namespace wheelset::server {

grpc::Status WheelsetService::analyse(grpc::ServerContext* ctx, const char* rpc, AnalysisKind kind,
                                      const v1::AnalysisRequest& req, v1::AnalysisReport* res) {
  return handleCall(ctx, rpc, {{"analysis", std::string(toString(kind))}}, [&](nlohmann::json& detail) {
    const AnalysisSpec s = toAnalysis(req, kind);
    if (isLongAnalysis(kind, s.options))
      throw ValidationError("options.method", "'" + s.options.text("method", "both") + "'",
                            "options.method is linear here; the time domain is a job (StartAnalysis)");
    // (free-motion, always in the time domain, has no quick RPC: StartAnalysis only.)
    checkBudget(estimateAnalysis(kind, s.analysis_case, s.options), options_.limits.call, "this analysis");
    checkCallDeadline(ctx, "before the analysis");
    const ComputeSlots::Slot slot = computeSlot(ctx, detail);
    const AnalysisReport r = runAnalysis(kind, s.analysis_case, s.options);
    checkCallDeadline(ctx, "during the analysis");
    proto::toMessage(r, modelVersion(), res);
  });
}

#define WHEELSET_ANALYSIS_RPC(Rpc, kind)                                                                       \
  grpc::Status WheelsetService::Rpc(grpc::ServerContext* ctx, const v1::AnalysisRequest* req, v1::AnalysisReport* res) { \
    return analyse(ctx, #Rpc, kind, *req, res);                                                                \
  }
WHEELSET_ANALYSIS_RPC(Modes, AnalysisKind::kModes)
WHEELSET_ANALYSIS_RPC(Receptance, AnalysisKind::kReceptance)
WHEELSET_ANALYSIS_RPC(TrackReceptance, AnalysisKind::kTrack)
WHEELSET_ANALYSIS_RPC(VerticalFrf, AnalysisKind::kFrf)
WHEELSET_ANALYSIS_RPC(VerticalSpectra, AnalysisKind::kSpectra)
WHEELSET_ANALYSIS_RPC(ContactForces, AnalysisKind::kForces)
WHEELSET_ANALYSIS_RPC(CreepCurve, AnalysisKind::kCreep)
WHEELSET_ANALYSIS_RPC(StationaryRegimes, AnalysisKind::kStationary)
WHEELSET_ANALYSIS_RPC(Stability, AnalysisKind::kStability)
WHEELSET_ANALYSIS_RPC(Parameters, AnalysisKind::kParameters)
WHEELSET_ANALYSIS_RPC(MotorCharacteristic, AnalysisKind::kMotor)
WHEELSET_ANALYSIS_RPC(Campbell, AnalysisKind::kCampbell)
#undef WHEELSET_ANALYSIS_RPC

grpc::Status WheelsetService::LinearForcedResponse(grpc::ServerContext* ctx, const v1::AnalysisRequest* req,
                                                   v1::AnalysisReport* res) {
  v1::AnalysisRequest r = *req;
  r.mutable_options()->insert({"method", "linear"});  // the default here; another value is refused
  return analyse(ctx, "LinearForcedResponse", AnalysisKind::kForced, r, res);
}

grpc::Status WheelsetService::StartAnalysis(grpc::ServerContext* ctx, const v1::StartAnalysisRequest* req,
                                            v1::StartJobResponse* res) {
  v1::JobRequest r;
  *r.mutable_analysis() = *req;
  return startJob(ctx, "StartAnalysis", r, res);
}

}  // namespace wheelset::server

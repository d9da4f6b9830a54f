#include "http_job_result.hpp"

#include "result_assembly.hpp"

namespace wheelset::server {

v1::Job fetchJob(RpcClient& rpc, const std::string& authorization, const std::string& job_id) {
  v1::GetJobRequest request;
  request.set_job_id(job_id);
  v1::GetJobResponse response;
  rpc.call("GetJob", authorization, request, &response);
  return std::move(*response.mutable_job());
}

v1::JobResult fetchJobResult(RpcClient& rpc, const std::string& authorization, const v1::Job& job,
                             std::int64_t max_bytes, const std::string& too_large) {
  if (job.result_bytes() <= 0 && !job.has_result())
    throw HttpError(409, "FAILED_PRECONDITION",
                    "job " + job.job_id() + " (" + v1::JobState_Name(job.state()) + ") has no result");
  if (job.result_bytes() > max_bytes)
    throw HttpError(413, "RESOURCE_EXHAUSTED",
                    "the result of job " + job.job_id() + " is " + std::to_string(job.result_bytes()) +
                        " bytes serialised, over this route's " + std::to_string(max_bytes) + ": " + too_large);
  if (job.has_result()) return job.result();
  grpc::ClientContext ctx;
  prepareContext(ctx, authorization);
  ctx.set_deadline(std::chrono::system_clock::now() + kResultStreamDeadline);
  v1::GetJobResultRequest request;
  request.set_job_id(job.job_id());
  const auto reader = rpc.stub().GetJobResult(&ctx, request);
  proto::ResultAssembler assembler;
  v1::JobResultChunk chunk;
  std::string broken;
  while (reader->Read(&chunk)) {
    try {
      assembler.add(chunk);
    } catch (const std::exception& e) {
      broken = e.what();
      ctx.TryCancel();
      break;
    }
  }
  const grpc::Status status = reader->Finish();
  noteCallerOf(ctx);
  if (!broken.empty()) throw HttpError(500, "INTERNAL", "GetJobResult " + job.job_id() + ": " + broken);
  if (!status.ok()) throw errorOfStatus(status, invalidFieldOf(ctx));
  try {
    return assembler.result();
  } catch (const std::exception& e) {
    throw HttpError(500, "INTERNAL", "GetJobResult " + job.job_id() + ": " + e.what());
  }
}

}  // namespace wheelset::server

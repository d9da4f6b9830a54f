#pragma once
// A job and its result for the HTTP routes (http_gateway.hpp): GetJob first (authorisation and
// existence, as for every route), then the result inline when GetJob carried it, else from
// GetJobResult's chunks (proto/convert/result_assembly.hpp).

#include <chrono>
#include <cstdint>
#include <string>

#include "http_rpc.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

/// How long streaming a result may take: the largest stored result (1e9 bytes) in chunks over
/// the in-process channel takes a few seconds; a minute leaves room for a loaded machine.
inline constexpr std::chrono::seconds kResultStreamDeadline{60};

/// GetJob of `job_id` (HttpError with the status's code when refused).
v1::Job fetchJob(RpcClient& rpc, const std::string& authorization, const std::string& job_id);

/// The job's result: HttpError 409 when it has none, 413 when it is larger than `max_bytes`
/// serialised (`too_large` then says what to use instead).
v1::JobResult fetchJobResult(RpcClient& rpc, const std::string& authorization, const v1::Job& job,
                             std::int64_t max_bytes, const std::string& too_large);

}  // namespace wheelset::server

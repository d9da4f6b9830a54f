#pragma once
// The evaluation cache of jobs that run in workers, which have no store: the server looks the
// job's cases up before it starts the worker (the hits travel as cache frames, so a row answered
// from the cache is `cached` as before) and stores the new values from the job's result after
// (what evaluateMany and evaluateOne stored themselves when jobs ran in the server).

#include <vector>

#include "job_store.hpp"

namespace wheelset::server {

/// The store's entries for the cases of a (validated) study or forced job; none for other kinds.
std::vector<v1::CaseResult> cachedEntriesFor(JobStore& store, const v1::JobRequest& request);
/// Stores the values the job computed (rows not `cached`, a forced response's values with its
/// operating point).
void storeComputedValues(JobStore& store, const v1::JobRequest& request, const v1::JobResult& result);

}  // namespace wheelset::server

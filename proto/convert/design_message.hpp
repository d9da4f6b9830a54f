#pragma once
// A design optimisation's result and its wheelset.v1 message, both ways: the server fills the
// message from the library's DesignResult, the CLI reads it back into one, and both print it with
// the same report (optimiser/design_report.hpp). Doubles travel as doubles: the round trip is exact.

#include <vector>

#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/optimiser/pareto.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::proto {

/// Everything but the history (it travels as the job's events).
void toMessage(const optimiser::DesignResult& d, v1::OptimisationResult* out);
optimiser::DesignResult fromMessage(const v1::OptimisationResult& m, std::vector<optimiser::NlpProgress> history = {});

void toMessage(const optimiser::ParetoResult& r, v1::ParetoFront* out);
optimiser::ParetoResult fromMessage(const v1::ParetoFront& m);

/// A design study's rows back as the library's result (the CLI's `study --server` and `job get`,
/// the HTTP gateway's study.csv: the same rows, so the same CSV).
optimiser::StudyResult fromMessage(const v1::StudyResult& m);

}  // namespace wheelset::proto

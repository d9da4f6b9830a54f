#pragma once
// What `wheelset pareto` prints and writes (pareto.csv, pareto.json into --out-dir), shared by the
// command and `job get`/`job watch` of a Pareto job.

#include "args.hpp"
#include "wheelset/optimiser/pareto.hpp"

namespace wheelset::cli {

void printPareto(const Args& a, const optimiser::ParetoSpec& spec, const optimiser::ParetoResult& r, double wall_time_s);

}  // namespace wheelset::cli

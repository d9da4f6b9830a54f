#pragma once
// What `wheelset study` writes and prints for a study's result (study.csv into --out-dir, the
// JSON with --json, else one line), shared by the command and by `job get|watch` of a study job.

#include "args.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::cli {

/// Writes study.csv (--out-dir, default .) and prints the result; wall_time_s is the study's.
void printStudy(const Args& a, const optimiser::StudySpec& s, const optimiser::StudyResult& r, double wall_time_s);

}  // namespace wheelset::cli

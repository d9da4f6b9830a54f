#pragma once
// The design study's options and its JSON, shared by `wheelset study` and the MPI study
// program, which must print the same document for the same options.

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "args.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::cli {

std::set<std::string> studyOptionNames();
std::set<std::string> studyFlagNames();
/// --variable (repeatable), --outputs, --design, --samples, --seed-samples, --threads and the
/// case options.
optimiser::StudySpec studySpecFromArgs(const Args& a);
/// `case`, `design`, `cases`, `failed`, `csv`, `rows` (one object per case: inputs and outputs,
/// or the error); the caller adds wall time and threads.
nlohmann::json studyJson(const optimiser::StudySpec& s, const optimiser::StudyResult& r, const std::string& csv_path);

}  // namespace wheelset::cli

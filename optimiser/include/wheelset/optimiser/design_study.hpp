#pragma once
// Design studies: a full-factorial grid or a seeded Latin-hypercube sample over any numeric case
// field or parameter-file key (AnalysisCase::set), any named outputs, evaluated as one batch.

#include <cstdint>
#include <string>
#include <vector>

#include "wheelset/optimiser/batch_evaluation.hpp"

namespace wheelset::optimiser {

struct StudyVariable {
  std::string name;  // a numeric case field or a parameter key
  double lower = 0, upper = 0;  // lower <= upper (equal: held fixed)
  int levels = 5;    // grid: points per variable (>= 1; 1 takes the lower value)
};

enum class StudyDesign { kGrid, kLatinHypercube };
std::string_view toString(StudyDesign d);
StudyDesign parseStudyDesign(std::string_view text, std::string_view field = "design");

struct StudySpec {
  AnalysisCase base;
  std::vector<StudyVariable> variables;
  std::vector<CaseOutput> outputs;
  StudyDesign design = StudyDesign::kGrid;
  int samples = 16;        // Latin hypercube: number of cases
  std::uint64_t seed = 1;  // Latin hypercube
  int threads = 0;         // 0: all cores
  void validate() const;   // ValidationError naming the field
};

struct StudyRow {
  std::vector<double> inputs;  // one per variable, in spec order
  CaseOutcome outcome;
};

struct StudyResult {
  std::vector<StudyRow> rows;
  int failed = 0;
};

/// The cases of a study, in row order (grid: the last variable varies fastest).
std::vector<std::vector<double>> studyPoints(const StudySpec& s);
StudyResult runStudy(const StudySpec& s, const BatchProgress& progress = {});
/// CSV: one row per case, every input then every output (empty when the case failed) and the
/// error; '#' header lines carry the base case as JSON.
void writeStudyCsv(const std::string& path, const StudySpec& s, const StudyResult& r);

}  // namespace wheelset::optimiser

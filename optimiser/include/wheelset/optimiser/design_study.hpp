#pragma once
// Design studies: a full-factorial grid or a seeded Latin-hypercube sample over any numeric case
// field or parameter-file key (AnalysisCase::set), any named outputs, evaluated as one batch.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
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

/// The inputs of a study's rows (one per variable, in spec order), in row order (grid: the last
/// variable varies fastest).
std::vector<std::vector<double>> studyPoints(const StudySpec& s);
/// How many rows the study has (studyPoints(s).size(), without building them).
std::size_t studyRowCount(const StudySpec& s);

/// Rows [begin, end) of a study (their inputs `points`, from studyPoints) as the cases to
/// evaluate: a row's case is the base case with every variable set to the row's input. Every
/// route expands a study here (the local runStudy, the server's chunks and evaluation-cache
/// lookups, the MPI program's ranks), so that their rows agree: a row whose inputs make no case
/// (a ValidationError) records it as its error, and the study goes on.
struct StudyExpansion {
  std::size_t first = 0;            // the range's first row
  std::vector<AnalysisCase> cases;  // the rows that make a case, in row order
  std::vector<std::size_t> rows;    // cases[j] is row rows[j] (of the whole study)
  std::vector<std::string> errors;  // one per row of the range: "" or why it makes no case

  /// The range's outcomes in row order, from those of `cases` (evaluated[j] for cases[j]); a
  /// row that made no case has ok = false and its error. Outcome: CaseOutcome, or any type with
  /// `ok` and `error` members.
  template <class Outcome>
  std::vector<Outcome> inRowOrder(std::vector<Outcome> evaluated) const {
    std::vector<Outcome> out(errors.size());
    for (std::size_t k = 0; k < errors.size(); ++k) out[k].error = errors[k];
    for (std::size_t j = 0; j < evaluated.size() && j < rows.size(); ++j) out[rows[j] - first] = std::move(evaluated[j]);
    return out;
  }
};
StudyExpansion expandStudy(const StudySpec& s, const std::vector<std::vector<double>>& points, std::size_t begin = 0,
                           std::size_t end = static_cast<std::size_t>(-1));

/// The rows of a study from their inputs and outcomes (both in row order), failures counted.
StudyResult studyResult(const std::vector<std::vector<double>>& points, std::vector<CaseOutcome> outcomes);

StudyResult runStudy(const StudySpec& s, const BatchProgress& progress = {});

/// What a reader of the study's rows must know, from the spec and the rows alone (so that every
/// route, local, server and MPI, derives the same): with linearised outputs among the outputs
/// (traction_force_rms_n, ...: they describe a steady state only about a stable regime,
/// linearOutputsDescribeSteadyState), the rows whose stability_margin_per_s is > 0, counted and
/// listed (numbered from 1 in row order); or, without stability_margin_per_s among the outputs,
/// that it should be requested alongside to tell. Empty otherwise.
std::vector<std::string> studyWarnings(const StudySpec& s, const StudyResult& r);
/// The same from the rows' stability margins already read off (the dashboard's parsed table):
/// `margins[k]` row k's stability_margin_per_s, std::nullopt for a failed row (ignored when the
/// spec does not request the margin).
std::vector<std::string> studyWarnings(const StudySpec& s, const std::vector<std::optional<double>>& margins);

/// CSV: one row per case, every input then every output (empty when the case failed) and the
/// error; '#' header lines carry the base case as JSON, then one "# warning: " line per
/// studyWarnings (comment lines, so the columns are as without them).
void writeStudyCsv(const std::string& path, const StudySpec& s, const StudyResult& r);
/// The same CSV to a stream (the HTTP gateway's study.csv: byte for byte the file's).
void writeStudyCsv(std::ostream& out, const StudySpec& s, const StudyResult& r);

}  // namespace wheelset::optimiser

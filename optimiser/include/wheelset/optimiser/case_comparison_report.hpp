#pragma once
// A case comparison (case_comparison.hpp) as the `compare` command prints and writes it: one
// renderer for every route (local, --server, the optimiser's compare table), so that they give
// the same text, JSON and CSV. The rows are the outputs; per case its value, and per case after
// the first its difference to the first, absolute and in %; n/a with its reason.

#include <nlohmann/json.hpp>
#include <ostream>

#include "wheelset/case/analysis_report.hpp"
#include "wheelset/optimiser/case_comparison.hpp"

namespace wheelset::optimiser {

inline constexpr const char* kCompareAnalysis = "compare";

/// {"reference": label of case 0,
///  "cases": [{"label", "case": its JSON}, ...],
///  "field_differences": [{"field", "values": [one per case]}, ...],
///  "outputs": [{"name", "unit", "meaning",
///               "cases": [{"label", "value": number|null, "error": text (n/a only),
///                          "difference": number|null, "difference_percent": number|null
///                          (both absent for case 0)}, ...]}, ...],
///  "not_evaluated": [labels of the cases without any value]}
/// Numbers are the doubles themselves (JSON round-trip), SI units as "unit" says.
nlohmann::json comparisonJson(const CaseComparison& c);

/// The CSV: one row per output; columns output, unit, then each case's label (its value), and
/// for each case after the first "<label> - <reference>" and "<label> - <reference> (%)";
/// then "n/a" (each n/a cell's case and reason, "; "-separated). Values in the shortest form
/// that reads back to the same double; "n/a" where there is none. Comment lines name the cases
/// and the fields that differ.
ReportTable comparisonTable(const CaseComparison& c);

/// The text table: the differing fields, then one line per output (name [unit], each case's
/// value, the differences to the reference, 6 significant digits), n/a cells numbered with
/// their reasons listed below the table.
void writeComparisonText(std::ostream& out, const CaseComparison& c);

/// analysis "compare", summary comparisonJson (pointer "/csv" for the table's file), one table
/// "compare" (comparisonTable).
AnalysisReport comparisonReport(const CaseComparison& c);

}  // namespace wheelset::optimiser

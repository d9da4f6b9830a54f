#pragma once
// The result of an analysis as data, independent of how it travels: a JSON summary (what the
// CLI prints with --json) and named tables (what it writes as CSV files). The local CLI, the
// server and the remote CLI route all carry this one type, so that they print the same JSON
// and write the same CSV.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace wheelset {

/// One CSV column: numbers, or text when `text` is non-empty (e.g. a rail condition).
struct ReportColumn {
  std::string name;            // header, with the unit
  std::vector<double> values;
  std::vector<std::string> text;
  std::size_t size() const { return text.empty() ? values.size() : text.size(); }
};

struct ReportTable {
  std::string name;                    // file stem, e.g. "rail_receptance_rigid"
  std::string json_pointer;            // where the summary refers to the file, e.g. "/csv"
  std::vector<std::string> comments;   // "# ..." lines before the header
  std::vector<ReportColumn> columns;   // all of the same length
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

/// A file the report carries verbatim, for formats that are not a table of columns (e.g. a
/// fitted parameter file, which its reader parses by its own rules).
struct ReportFile {
  std::string name;          // file name, e.g. "lema_calibrated.csv"
  std::string json_pointer;  // where the summary refers to the file
  std::string text;
};

struct AnalysisReport {
  std::string analysis;                // e.g. "track"
  nlohmann::json summary;              // carries "case": the exact case that produced it
  std::vector<ReportTable> tables;
  std::vector<ReportFile> files;
  std::vector<std::string> warnings;   // e.g. loss of contact beyond the model's validity
};

/// Writes a table as CSV: the comment lines, the header, then one line per row, every number in
/// its shortest round-trip form (writeCsvNumber, numerics/csv_text.hpp: it reads back as the same
/// double). A text cell holding a comma, a quote or a line break is quoted (RFC 4180).
void writeCsv(std::ostream& out, const ReportTable& table);

}  // namespace wheelset

#include "wheelset/case/analysis_report.hpp"

#include <cassert>

#include "wheelset/numerics/csv_text.hpp"

namespace wheelset {

namespace {
void writeTextCell(std::ostream& out, const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) {
    out << s;
    return;
  }
  out << '"';
  for (char c : s) out << (c == '"' ? "\"\"" : std::string(1, c));
  out << '"';
}
}  // namespace

void writeCsv(std::ostream& out, const ReportTable& table) {
  for (const auto& c : table.comments) out << "# " << c << '\n';
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << table.columns[c].name;
  out << '\n';
  const std::size_t n = table.rows();
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const ReportColumn& col = table.columns[c];
      assert(col.size() == n);
      if (c) out << ',';
      if (col.text.empty()) writeCsvNumber(out, col.values[r]);
      else writeTextCell(out, col.text[r]);
    }
    out << '\n';
  }
}

}  // namespace wheelset

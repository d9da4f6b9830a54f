#pragma once
// Text helpers of the project's CSV readers (parameter files, measurement files) and writers
// (analysis tables, design studies).

#include <charconv>
#include <cmath>
#include <ostream>
#include <string>
#include <string_view>

namespace wheelset {

/// The text without leading and trailing blanks, tabs and carriage returns (CRLF files).
inline std::string trimCsvCell(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

/// Writes a number as a CSV cell in its shortest round-trip form (std::to_chars: 0.1325, not
/// 0.13250000000000001): strtod or Python's float() reads back the same double, bit for bit.
/// NaN is "nan" whatever its sign bit, infinities "inf" and "-inf".
inline void writeCsvNumber(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  char buf[32];  // the longest shortest form, e.g. -2.2250738585072014e-308, is 24 characters
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.write(buf, r.ptr - buf);
}

}  // namespace wheelset

#pragma once
// Text helpers of the project's CSV readers (parameter files, measurement files).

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

}  // namespace wheelset

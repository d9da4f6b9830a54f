#pragma once
// An enum of wheelset.v1 typed by a user as a word: "running" or "JOB_STATE_RUNNING", any case,
// as `wheelset job list --state` and the HTTP gateway's ?state= / ?kind= take them. Each caller
// raises its own error (ValidationError, HttpError) naming its own option.

#include <cctype>
#include <optional>
#include <string>
#include <string_view>

namespace wheelset::proto {

/// The value `text` names (with or without `prefix`, e.g. "JOB_KIND_"), std::nullopt when it
/// names none or the UNSPECIFIED value. `parse`: the generated <Enum>_Parse.
template <class Enum, class Parse>
std::optional<Enum> parseEnumWord(std::string_view text, std::string_view prefix, Parse parse) {
  std::string upper;
  for (char c : text) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper.rfind(prefix, 0) != 0) upper.insert(0, prefix);
  Enum value{};
  if (!parse(upper, &value) || value == Enum{}) return std::nullopt;
  return value;
}

}  // namespace wheelset::proto

#pragma once
// What both fuzz targets hold every input to: a rejection is a ValidationError that names a
// field, its value and a rule in text that survives being put in JSON (the server's log and
// results, the CLI's --json); an accepted case is valid, finite and survives its JSON round
// trip unchanged. A violation aborts, so libFuzzer keeps the input as a crash.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// Invalid UTF-8 makes nlohmann's dump throw (type_error 316).
inline bool isUtf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

inline void checkRejection(const ValidationError& e) {
  check(!e.field().empty() && !e.value().empty() && !e.rule().empty(),
        std::string("a ValidationError without field, value or rule: ") + e.what());
  check(isUtf8(e.what()), "a ValidationError message that is not UTF-8: " + nlohmann::json(e.what()).dump(
                                                           -1, ' ', true, nlohmann::json::error_handler_t::replace));
}

/// Every number of an accepted case is finite (toJson writes NaN and inf as null).
inline void checkFinite(const nlohmann::json& j, const std::string& where) {
  for (const auto& [k, v] : j.items()) {
    if (v.is_structured()) checkFinite(v, where + "." + k);
    else if (v.is_number_float()) check(std::isfinite(v.get<double>()), "a non-finite value accepted: " + where + "." + k);
  }
}

inline void checkAcceptedCase(const AnalysisCase& c) {
  try {
    c.validate();
  } catch (const ValidationError& e) {
    fail(std::string("an accepted case fails validate(): ") + e.what());
  }
  const nlohmann::json j = c.toJson();
  checkFinite(j, "case");
  std::string text;
  try {
    text = j.dump();
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("an accepted case cannot be written as JSON: ") + e.what());
  }
  AnalysisCase back;
  try {
    back = AnalysisCase::fromJson(nlohmann::json::parse(text));
  } catch (const std::exception& e) {
    fail("an accepted case is rejected after its JSON round trip: " + std::string(e.what()) + "\n  " + text);
  }
  check(back.toJson() == j, "the JSON round trip changes the case:\n  " + text + "\n  " + back.toJson().dump());
}

}  // namespace wheelset::fuzz

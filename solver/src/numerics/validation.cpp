#include "wheelset/numerics/validation.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <string>
#include <utility>

namespace wheelset {

std::string cutForMessage(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  const std::string tail = "... (" + std::to_string(text.size()) + " characters)";
  std::size_t keep = max > tail.size() ? max - tail.size() : 0;
  // Back off to the start of a UTF-8 character: continuation bytes are 10xxxxxx.
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
  return std::string(text.substr(0, keep)) + tail;
}

namespace {
std::string messageOf(ValidationError::Kind kind, const std::string& field, const std::string& value,
                      const std::string& rule) {
  const char* what = kind == ValidationError::Kind::kOutsideDomain ? "Outside the model's domain. " : "Invalid input. ";
  return what + field + " = " + value + ". Violated constraint: " + rule;
}
}  // namespace

ValidationError::ValidationError(std::string field, std::string value, std::string rule, Kind kind)
    : std::invalid_argument(messageOf(kind, cutForMessage(field, kMaxEchoedFieldChars),
                                      cutForMessage(value, kMaxEchoedValueChars), cutForMessage(rule, kMaxEchoedRuleChars))),
      field_(cutForMessage(field, kMaxEchoedFieldChars)),
      value_(cutForMessage(value, kMaxEchoedValueChars)),
      rule_(cutForMessage(rule, kMaxEchoedRuleChars)),
      kind_(kind) {}

ValidationError ValidationError::renamed(std::string field, std::string rule) const {
  return ValidationError(std::move(field), value_, std::move(rule), kind_);
}

ValidationError withTypedNames(const ValidationError& e, std::initializer_list<TypedName> names) {
  auto rename = [&](std::string t) {
    for (const TypedName& n : names) {
      if (n.library.empty()) continue;
      for (auto at = t.find(n.library); at != std::string::npos; at = t.find(n.library, at + n.typed.size()))
        t.replace(at, n.library.size(), n.typed);
    }
    return t;
  };
  return e.renamed(rename(e.field()), rename(e.rule()));
}

std::string formatValue(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string formatFixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string indexedField(std::string_view name, std::size_t i) {
  // Built with append: g++ 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string s(name);
  s += '[';
  s += std::to_string(i);
  s += ']';
  return s;
}

double parseNumber(const std::string& text, std::string_view field) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw ValidationError(std::string(field), "'" + text + "'", std::string(field) + " is a number");
  requireFinite(field, v);
  return v;
}

long long parseInteger(const std::string& text, std::string_view field, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < lo || v > hi)
    throw ValidationError(std::string(field), "'" + text + "'", std::string(field) + " is an integer");
  return v;
}

// Every check below tests its condition first and builds the message only on failure: the
// frequency loops validate on every call, and a passing check must not allocate.
namespace {
[[noreturn]] void fail(std::string_view field, double v, std::string rule) {
  throw ValidationError(std::string(field), formatValue(v), std::move(rule));
}
}  // namespace

void require(bool ok, std::string_view field, double v, std::string_view rule) {
  if (!ok) fail(field, v, std::string(rule));
}

void requireInDomain(bool ok, std::string_view field, double v, std::string_view rule) {
  if (!ok)
    throw ValidationError(std::string(field), formatValue(v), std::string(rule), ValidationError::Kind::kOutsideDomain);
}

void requireFinite(std::string_view field, double v) {
  if (!std::isfinite(v)) fail(field, v, std::string(field) + " is finite");
}

void requirePositive(std::string_view field, double v) {
  requireFinite(field, v);
  if (!(v > 0.0)) fail(field, v, std::string(field) + " > 0");
}

void requireNonNegative(std::string_view field, double v) {
  requireFinite(field, v);
  if (!(v >= 0.0)) fail(field, v, std::string(field) + " >= 0");
}

void requireInOpenRange(std::string_view field, double v, double lo, double hi) {
  requireFinite(field, v);
  if (!(v > lo && v < hi)) fail(field, v, formatValue(lo) + " < " + std::string(field) + " < " + formatValue(hi));
}

void requireInClosedRange(std::string_view field, double v, double lo, double hi) {
  requireFinite(field, v);
  if (!(v >= lo && v <= hi)) fail(field, v, formatValue(lo) + " <= " + std::string(field) + " <= " + formatValue(hi));
}

void requireLess(std::string_view field, double v, std::string_view bound_name, double bound) {
  requireFinite(field, v);
  if (!(v < bound))
    fail(field, v, std::string(field) + " < " + std::string(bound_name) + " (= " + formatValue(bound) + ")");
}

}  // namespace wheelset

#include "wheelset/numerics/validation.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <string>
#include <utility>

namespace wheelset {

ValidationError::ValidationError(std::string field, std::string value, std::string rule)
    : std::invalid_argument("Invalid input. " + field + " = " + value +
                            ". Violated constraint: " + rule),
      field_(std::move(field)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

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

void requireFiniteResult(std::string_view what, double value, std::string_view where) {
  if (!std::isfinite(value))
    throw ValidationError(std::string(what) + " " + std::string(where), formatValue(value),
                          "the result is finite (inputs outside the model's numerical range?)");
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

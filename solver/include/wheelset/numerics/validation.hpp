#pragma once
// Input validation shared by every parameter struct. An error names the field, the offending
// value and the violated rule, in the style of Ceres' Options::IsValid:
//   "Invalid input. axle.length = -1. Violated constraint: axle.length > 0"
// NaN and infinity are rejected by every numeric check unless the rule explicitly allows inf.

#include <stdexcept>
#include <string>
#include <string_view>

namespace wheelset {

/// Thrown for bad user input (parameters, grids, tables). Internal invariants use assert.
class ValidationError : public std::invalid_argument {
 public:
  ValidationError(std::string field, std::string value, std::string rule);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string field_, value_, rule_;
};

/// Formats a double exactly enough to be re-read (shortest round-trip form).
std::string formatValue(double v);
/// v with `digits` digits after the point (e.g. a percentage for a table: "15.8").
std::string formatFixed(double v, int digits);
/// "name[i]", the field name of element i of a list.
std::string indexedField(std::string_view name, std::size_t i);

void requireFinite(std::string_view field, double v);
void requirePositive(std::string_view field, double v);            // finite, > 0
void requireNonNegative(std::string_view field, double v);         // finite, >= 0
void requireInOpenRange(std::string_view field, double v, double lo, double hi);    // lo < v < hi
void requireInClosedRange(std::string_view field, double v, double lo, double hi);  // lo <= v <= hi
void requireLess(std::string_view field, double v, std::string_view bound_name, double bound);
/// A computed result must be finite: inputs inside their domains can still lie outside a model's
/// numerical range. Throws ValidationError naming what was computed and where.
void requireFiniteResult(std::string_view what, double value, std::string_view where);
/// Text that is a whole, finite decimal number (an option's value, a list item); otherwise
/// ValidationError(field, 'text', "<field> is a number").
double parseNumber(const std::string& text, std::string_view field);
/// Text that is a whole decimal integer in [lo, hi]; otherwise
/// ValidationError(field, 'text', "<field> is an integer").
long long parseInteger(const std::string& text, std::string_view field, long long lo, long long hi);
/// Generic rule: throws ValidationError(field, value, rule) when !ok.
void require(bool ok, std::string_view field, double v, std::string_view rule);

}  // namespace wheelset

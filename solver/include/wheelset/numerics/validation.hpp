#pragma once
// Input validation shared by every parameter struct. An error names the field, the offending
// value and the violated rule, in the style of Ceres' Options::IsValid:
//   "Invalid input. axle.length = -1. Violated constraint: axle.length > 0"
// NaN and infinity are rejected by every numeric check unless the rule explicitly allows inf.

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wheelset {

// An error echoes what the user sent, and a value may be a whole document: each part of the
// message is cut so that the message stays far below gRPC's 8 KiB metadata limit for a status
// (a longer one reaches the client as RESOURCE_EXHAUSTED instead of the error).
inline constexpr std::size_t kMaxEchoedValueChars = 100;   // a number, a name, the start of a text
inline constexpr std::size_t kMaxEchoedFieldChars = 200;   // a field path with a user-typed key
inline constexpr std::size_t kMaxEchoedRuleChars = 2000;   // the longest rule lists every output name

/// `text` if at most `max` characters, else its start, "..." and its length, `max` characters in
/// all, never splitting a UTF-8 character (cutting a cut text changes nothing).
std::string cutForMessage(std::string_view text, std::size_t max);

/// Thrown for bad user input (parameters, grids, tables). Internal invariants use assert.
/// Kind kOutsideDomain: every stated rule holds, but solving the model shows the case lies
/// outside its domain (no stationary regime at the operating point): the user must change the
/// named input all the same, and a service answers OUT_OF_RANGE rather than INVALID_ARGUMENT.
class ValidationError : public std::invalid_argument {
 public:
  enum class Kind { kInvalidInput, kOutsideDomain };
  /// field, value and rule are cut to kMaxEchoed*Chars.
  ValidationError(std::string field, std::string value, std::string rule, Kind kind = Kind::kInvalidInput);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }
  Kind kind() const { return kind_; }
  bool outsideDomain() const { return kind_ == Kind::kOutsideDomain; }
  /// The same error (kind and value kept) naming the field as the caller's user typed it.
  ValidationError renamed(std::string field, std::string rule) const;
  ValidationError renamed(std::string field) const { return renamed(std::move(field), rule_); }

 private:
  std::string field_, value_, rule_;
  Kind kind_;
};

/// A library name and the name the caller's user typed for it ("time.sample_rate",
/// "options.sample-rate"); "" as `typed` drops the library name (a prefix such as "study.").
struct TypedName {
  std::string_view library;
  std::string typed;
};
/// e with every library name in `names` replaced in its field and rule.
ValidationError withTypedNames(const ValidationError& e, std::initializer_list<TypedName> names);
/// Runs f; a ValidationError it throws is rethrown naming the fields as the user typed them.
template <class F>
void namingAsTyped(F&& f, std::initializer_list<TypedName> names) {
  try {
    f();
  } catch (const ValidationError& e) {
    throw withTypedNames(e, names);
  }
}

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
/// Text that is a whole, finite decimal number (an option's value, a list item); otherwise
/// ValidationError(field, 'text', "<field> is a number").
double parseNumber(const std::string& text, std::string_view field);
/// Text that is a whole decimal integer in [lo, hi]; otherwise
/// ValidationError(field, 'text', "<field> is an integer").
long long parseInteger(const std::string& text, std::string_view field, long long lo, long long hi);
/// Generic rule: throws ValidationError(field, value, rule) when !ok.
void require(bool ok, std::string_view field, double v, std::string_view rule);
/// A condition found by solving the model (a stationary regime exists at this speed): throws
/// ValidationError(field, value, rule, Kind::kOutsideDomain) when !ok.
void requireInDomain(bool ok, std::string_view field, double v, std::string_view rule);

}  // namespace wheelset

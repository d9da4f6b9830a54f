#pragma once
// The field a ValidationError names, or "" when the call throws none: tests assert which field
// a rejection names, not only that it throws.

#include <string>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

template <class F>
std::string rejectedField(F&& f) {
  try {
    f();
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "";
}

}  // namespace wheelset

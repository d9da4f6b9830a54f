#pragma once
// The derivative of a vector function of a parameter by central differences, or, at the edge of
// the parameter's domain (a damping degree of 0, where the model refuses the other side), by
// second-order one-sided differences on the side the model accepts.

#include "wheelset/continuation/dynamical_system.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation::detail {

/// at(k): the function at the parameter + k h.
template <class F>
Vector parameterDifference(const F& at, double h) {
  try {
    return (at(1.0) - at(-1.0)) / (2.0 * h);
  } catch (const ValidationError&) {
    try {
      return (-3.0 * at(0.0) + 4.0 * at(1.0) - at(2.0)) / (2.0 * h);
    } catch (const ValidationError&) {
      return (3.0 * at(0.0) - 4.0 * at(-1.0) + at(-2.0)) / (2.0 * h);
    }
  }
}

}  // namespace wheelset::continuation::detail

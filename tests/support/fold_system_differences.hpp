#pragma once
// Central differences of the fold-of-cycles system's residual (continuation::CycleFoldSystem),
// column by column, each unknown k stepped by scaled_step / weights[k] (the same change in the
// weighted norm the continuation measures), the references held: the check of its Jacobian.

#include "wheelset/continuation/two_parameter.hpp"

namespace wheelset::test {

inline continuation::Matrix foldSystemDifferences(continuation::CycleFoldSystem& f, const continuation::Vector& u,
                                                  double scaled_step) {
  continuation::Matrix d(f.size() - 1, f.size());
  for (int k = 0; k < f.size(); ++k) {
    const double h = scaled_step / f.weights()[k];
    continuation::Vector up = u, down = u;
    up[k] += h;
    down[k] -= h;
    d.col(k) = (f.residual(up) - f.residual(down)) / (2 * h);
  }
  return d;
}

}  // namespace wheelset::test

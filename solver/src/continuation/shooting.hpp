#pragma once
// Multiple shooting of periodic orbits (cycle_continuation.hpp): the RK4 flow of a segment with
// its variational equations, the shooting residual and its Jacobian, the monodromy matrix.

#include <vector>

#include "wheelset/continuation/cycle_continuation.hpp"

namespace wheelset::continuation::detail {

/// RK4 from x over `steps` steps of duration/steps at p; `phi` (when given) receives
/// d(end)/d(x), the variational equations integrated by the same RK4 stages.
Vector flow(const DynamicalSystem& s, const Vector& x, const Parameters& p, double duration, int steps,
            Matrix* phi = nullptr);

/// d flow / d p_which by central differences (one-sided, second order, at the edge of the
/// parameter's domain, where the model refuses one side).
Vector flowParameterDerivative(const DynamicalSystem& s, const Vector& x, const Parameters& p, int which,
                               double duration, int steps);

/// Unknowns of a cycle: U = [x_0, ..., x_{m-1}, T, p1] (m n + 2).
struct ShootingLayout {
  int n = 0, m = 0, steps_per_segment = 0;
  int size() const { return n * m + 2; }
  int periodIndex() const { return n * m; }
  int parameterIndex() const { return n * m + 1; }
};
/// The layout for a cycle near x at p of about `period`: so's steps, or `fixed_steps` (a
/// branch's) when > 0, or the automatic choice (ShootingOptions::steps_per_period = 0).
ShootingLayout layoutOf(const DynamicalSystem& s, const ShootingOptions& so, const Vector& x, const Parameters& p,
                        double period, int fixed_steps = 0);

/// Residual [phi(x_k, T/m) - x_{k+1} (k < m), d·(x_0 - x̂)] and, when `jacobian` is given,
/// its derivative in U ((m n + 1) x (m n + 2)), the segments' Phi_k in `phis`. The phase
/// condition's x̂ (`phase_point`) and d (`phase_direction`, e.g. f(x̂)) are of size n (on x_0:
/// Poincaré's) or n m (on all the segment starts [x_0 .. x_{m-1}]).
Vector shootingResidual(const DynamicalSystem& s, const ShootingLayout& l, const Vector& u, const Parameters& base,
                        const Vector& phase_point, const Vector& phase_direction, Matrix* jacobian,
                        std::vector<Matrix>* phis = nullptr);

/// Sorts the multipliers (decreasing modulus), takes the one nearest 1 as the trivial one and
/// counts the others outside the unit circle.
void setMultipliers(Cycle& c, std::vector<std::complex<double>> multipliers);

/// The cycle at U from its segments' Phi_k: multipliers, stability, amplitudes.
Cycle makeCycle(const DynamicalSystem& s, const ShootingLayout& l, const Vector& u,
                const Parameters& base, const std::vector<Matrix>& phis);

Parameters cycleParameters(const ShootingLayout& l, const Vector& u, const Parameters& base);

/// Classification counts of the non-trivial multipliers.
int countPeriodDoubling(const Cycle& c);  // real multipliers below -1
int countTorus(const Cycle& c);           // complex multipliers outside the unit circle

/// True when a non-trivial multiplier lies within 1e-3 of 1 (a fold of cycles).
bool hasSecondUnitMultiplier(const Cycle& c);
/// The largest state amplitude of a cycle in the system's scaled units.
double scaledAmplitude(const DynamicalSystem& s, const Cycle& c);

}  // namespace wheelset::continuation::detail

#pragma once
// Longitudinal creep force by Polach's model (Wear 258, 2005), MODEL.md §5:
//   F = (2 Q mu / pi) [ k_A eps / (1 + (k_A eps)^2) + arctan(k_S eps) ],
//   eps = pi G a b c11 s / (4 Q mu),   mu = mu_0 [ (1 - A) e^(-B w) + A ],   w = |s| V,
// with the Hertz semi-axes a, b following the wheel load (a, b ~ Q^(1/3)) and Kalker's c11.
// Note (k_A eps)^2, not k_A eps^2. F and s are signed: F > 0 drives the vehicle (s > 0: the
// wheel periphery runs faster than the vehicle). The initial slope is
// dF/ds(0) = G a b c11 (k_A + k_S) / 2: Kalker's linear value when k_A = k_S = 1.
// Templated on the scalar so that the drive model can be differentiated automatically.

#include <cmath>
#include <string_view>

#include "wheelset/numerics/dual.hpp"
#include "wheelset/contact/hertz_contact.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

enum class RailCondition { kDry, kWet };
std::string_view toString(RailCondition c);
RailCondition parseRailCondition(std::string_view text, std::string_view field = "condition");

/// Polach's parameters (dimensionless but B in s/m).
struct PolachParameters {
  double initial_slope_reduction = 1.0;  // k_A in (0, 1]
  double slip_slope_reduction = 0.4;     // k_S in (0, k_A]
  double max_friction = 0.55;            // mu_0 > 0 (set to mu_s to vary the static friction)
  double friction_limit_ratio = 0.4;     // A = mu_inf / mu_0 in (0, 1]
  double friction_decay_s_m = 0.6;       // B >= 0, s/m

  void validate() const;
  static PolachParameters fromTable(const ParameterTable& t, RailCondition c);
  /// Copy with mu_0 = mu_s (0 < mu_s <= 1).
  PolachParameters withStaticFriction(double mu_s) const;
};

/// The contact as the creep model sees it: semi-axes at the reference load and c11.
struct CreepContact {
  double shear_modulus_pa = 81e9;
  double reference_load_n = 100e3;
  double semi_axis_x_m = 0;  // a at the reference load (rolling direction)
  double semi_axis_y_m = 0;  // b at the reference load
  double c11 = 0;            // Kalker, for nu and a/b
  /// Hertz contact of the wheel on the rail at the reference load, c11 from Kalker's table.
  static CreepContact fromHertz(const HertzContact& h, const Material& m, double reference_load_n);
};

class PolachCreepModel {
 public:
  PolachCreepModel(const PolachParameters& p, const CreepContact& c);
  const PolachParameters& parameters() const { return p_; }
  const CreepContact& contact() const { return c_; }

  /// Friction coefficient at slip velocity w (m/s).
  template <class T>
  T friction(const T& slip_velocity) const {
    using std::abs;
    using std::exp;
    return p_.max_friction *
           ((1.0 - p_.friction_limit_ratio) * exp(-p_.friction_decay_s_m * abs(slip_velocity)) + p_.friction_limit_ratio);
  }

  /// Creep force (N) at creepage s, running speed V (m/s) and wheel load Q (N). A wheel load
  /// Q <= 0 means the wheel has lost contact: no creep force (the time-domain drive counts it).
  template <class T>
  T force(const T& creepage, double speed_m_s, const T& load_n) const {
    using std::atan;
    using std::pow;
    if (valueOf(load_n) <= 0.0) return T(0.0);  // NaN still propagates: it is an error upstream
    const T mu = friction(T(creepage * speed_m_s));
    const T load_ratio = load_n / c_.reference_load_n;
    const T ab = c_.semi_axis_x_m * c_.semi_axis_y_m * pow(load_ratio, 2.0 / 3.0);  // a b ~ Q^(2/3)
    const T eps = (M_PI * c_.shear_modulus_pa * c_.c11) * ab * creepage / (4.0 * load_n * mu);
    const T ka_eps = p_.initial_slope_reduction * eps;
    return (2.0 * load_n * mu / M_PI) * (ka_eps / (1.0 + ka_eps * ka_eps) + atan(T(p_.slip_slope_reduction * eps)));
  }

  /// The factors of force() that depend on the wheel load only, for evaluating many creepages
  /// at one load: the time-domain forced response computes them once per load sample, not on
  /// every right-hand side (the Q^(2/3) power alone cost more than the rest of the force).
  struct LoadTerms {
    double load_n = 0;                  // Q; <= 0: the wheel has lost contact, no force
    double force_per_friction_n = 0;    // 2 Q / pi
    double eps_per_creepage_mu = 0;     // pi G c11 a b(Q) / (4 Q): eps = this s / mu
  };
  LoadTerms loadTerms(double load_n) const;
  /// force(creepage, speed, Q) from the load's terms: the same formula, factored (equal to
  /// round-off; test_motor_creep compares them).
  /// Templated like force(creepage, speed, Q) (dual numbers for exact Jacobians at constant loads).
  template <class T>
  T force(const T& creepage, double speed_m_s, const LoadTerms& q) const {
    using std::atan;
    if (q.load_n <= 0.0) return T(0.0);
    const T mu = friction(T(creepage * speed_m_s));
    const T eps = q.eps_per_creepage_mu * creepage / mu;
    const T ka_eps = p_.initial_slope_reduction * eps;
    return q.force_per_friction_n * mu * (ka_eps / (1.0 + ka_eps * ka_eps) + atan(T(p_.slip_slope_reduction * eps)));
  }

  /// Linear Kalker force per unit creepage at load Q: G a b c11 (N).
  double kalkerSlope(double load_n) const;
  /// Creepage of the adhesion limit (the maximum of F over s > 0) at speed V and load Q, by a
  /// logarithmic scan of the exact slope dF/ds on [1e-5 s_max, s_max] and Illinois refinement of
  /// its first zero to a few ulp of the creepage; and the force there.
  /// At low speed the friction hardly falls with slip velocity and F may keep rising up to
  /// s_max: then `found` is false and the values are those at the end of the range.
  struct AdhesionLimit {
    bool found = false;
    double creepage = 0;
    double force_n = 0;
  };
  static constexpr double kMaxCreepage = 0.5;  // beyond it (wheel 1.5 x faster) no traction regime
  AdhesionLimit adhesionLimit(double speed_m_s, double load_n, double s_max = kMaxCreepage) const;
  /// The same, throwing ValidationError (naming the speed) when there is no maximum.
  AdhesionLimit requireAdhesionLimit(double speed_m_s, double load_n) const;

 private:
  PolachParameters p_;
  CreepContact c_;
};

}  // namespace wheelset

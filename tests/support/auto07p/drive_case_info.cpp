// Prints the AUTO-07p harness's case (wheelset_drive_rhs.h) as JSON: the parameters at the
// stationary regime, its state, the scales of AUTO's variables, the guidance data for the
// traction force, and the Jacobian's eigenvalues at the regime (for the run script's report).
// Usage: wheelset_auto_drive_info [undamped(0|1) [mu_s (<=0: nominal adhesion limit) [kappa]]]

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>

#include "wheelset_drive_rhs.h"

int main(int argc, char** argv) {
  const int undamped = argc > 1 ? std::atoi(argv[1]) : 0;
  const double mu = argc > 2 ? std::atof(argv[2]) : 0.0;
  const double kappa = argc > 3 ? std::atof(argv[3]) : 2.0;
  wheelset_drive_case c;
  if (wheelset_drive_setup(undamped, mu, kappa, &c) != 0) return 1;
  constexpr int n = WHEELSET_DRIVE_STATES;
  double f[n], jac[n * n];
  if (wheelset_drive_rhs(c.par, c.equilibrium, f, jac) != 0) return 1;
  const Eigen::Map<Eigen::Matrix<double, n, n>> a(jac);
  Eigen::EigenSolver<Eigen::Matrix<double, n, n>> es(a);
  std::printf("{\"par\": [%.17g, %.17g, %.17g, %.17g, %.17g],\n", c.par[0], c.par[1], c.par[2], c.par[3], c.par[4]);
  std::printf(" \"creepage_ratio\": %.17g, \"creepage\": %.17g, \"adhesion_creepage\": %.17g,\n", c.creepage_ratio,
              c.creepage, c.adhesion_creepage);
  std::printf(" \"guidance_stiffness_n_m\": %.17g, \"guidance_damping_ns_m\": %.17g, \"wheelset_mass_kg\": %.17g,\n",
              c.guidance_stiffness_n_m, c.guidance_damping_ns_m, c.wheelset_mass_kg);
  std::printf(" \"static_load_n\": %.17g, \"coupling_stiffness_nm_rad\": %.17g,\n", c.static_load_n,
              c.coupling_stiffness_nm_rad);
  std::printf(" \"equilibrium\": [");
  for (int k = 0; k < n; ++k) std::printf("%s%.17g", k ? ", " : "", c.equilibrium[k]);
  std::printf("],\n \"scale\": [");
  for (int k = 0; k < n; ++k) std::printf("%s%.17g", k ? ", " : "", c.scale[k]);
  std::printf("],\n \"residual\": [");
  for (int k = 0; k < n; ++k) std::printf("%s%.17g", k ? ", " : "", f[k]);
  std::printf("],\n \"eigenvalues\": [");
  for (int k = 0; k < n; ++k)
    std::printf("%s[%.17g, %.17g]", k ? ", " : "", es.eigenvalues()[k].real(), es.eigenvalues()[k].imag());
  std::printf("]}\n");
  return 0;
}

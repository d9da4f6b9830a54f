/* The drive model's right-hand side for AUTO-07p (tests/support/auto07p): a C interface to
 * DriveModel::derivative<double>(y, Q0, Q0) of the fixed-speed drive (drive_model.hpp), for an
 * independent check of the project's continuation library against AUTO. The shim
 * (drive_rhs_shim.cpp) uses the drive model only, none of the continuation code.
 *
 * Parameters (AUTO's PAR(1..5), par[0..4] here):
 *   par[0] zeta_a  coupling damping degree     (DriveParameters::coupling_damping_degree)
 *   par[1] zeta_y  guidance damping degree     (DriveParameters::guidance_damping_degree)
 *   par[2] zeta_t  torsion modal damping ratio (WheelsetParameters::modal_damping_ratio)
 *   par[3] mu_s    static friction (Polach's mu_0 = mu_s)
 *   par[4] V       running speed, m/s
 * The case fixes the rest: the reference set on a dry rail. */
#ifndef WHEELSET_DRIVE_RHS_H
#define WHEELSET_DRIVE_RHS_H

#ifdef __cplusplus
extern "C" {
#endif

enum { WHEELSET_DRIVE_STATES = 9, WHEELSET_DRIVE_PARAMETERS = 5 };

typedef struct {
  double par[WHEELSET_DRIVE_PARAMETERS];     /* the parameters at the case's point */
  double creepage_ratio;                     /* kappa: s_0 / s_adh */
  double creepage;                           /* s_0 of the stationary regime */
  double adhesion_creepage;                  /* s_adh at V, Q0 */
  double equilibrium[WHEELSET_DRIVE_STATES]; /* the stationary regime's state */
  double scale[WHEELSET_DRIVE_STATES];       /* y = equilibrium + scale * u (AUTO's u) */
  double guidance_stiffness_n_m;             /* k_y per box */
  double guidance_damping_ns_m;              /* c_y per box at par[1] */
  double wheelset_mass_kg;                   /* m_w, for c_y(zeta_y) = zeta_y sqrt(2 k_y m_w) */
  double static_load_n;                      /* Q0 */
  double coupling_stiffness_nm_rad;          /* k_a */
} wheelset_drive_case;

/* The case: undamped = 0: the reference set (mu_s <= 0: the static friction for which the
 * adhesion limit carries the nominal torque, staticFrictionForNominalAdhesionLimit); undamped = 1:
 * zeta_a = zeta_y = zeta_t = 0. The speed puts the motor's stationary regime at creepage ratio
 * kappa (speedAtCreepageRatio), and the equilibrium is the balanced regime nearest kappa s_adh.
 * Returns 0, or -1 (message on stderr). Call once before wheelset_drive_rhs. */
int wheelset_drive_setup(int undamped, double mu_s, double kappa, wheelset_drive_case* out);

/* dy = f(y, par); when dfdy is not NULL also df/dy (column-major, 9 x 9, from dual numbers).
 * Thread-safe (models are cached per parameter vector). Returns 0, or -1. f is affine in zeta_a,
 * zeta_y and zeta_t, and is extended so below 0 (where the model refuses a damping degree or
 * ratio): AUTO's steps may pass zeta = 0. */
int wheelset_drive_rhs(const double* par, const double* y, double* dy, double* dfdy);

/* Traction force to the bogie T = 2 k_y x + 2 c_y x' at y, par. */
double wheelset_drive_traction(const double* par, const double* y);

#ifdef __cplusplus
}
#endif

#endif

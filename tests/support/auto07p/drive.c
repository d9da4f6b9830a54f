/* AUTO-07p equations of the fixed-speed drive (drive_model.hpp, DriveModel::derivative with
 * constant wheel loads Q0), through the C interface of wheelset_drive_rhs.h: an independent
 * continuation of the project's model by AUTO (run_auto_drive.py drives it).
 *
 * AUTO's variables are scaled deviations from the stationary regime y_0 of the case:
 * y = y_0 + S u (S: the case's scales), so that AUTO's tolerances, relative to 1 + |u|, weigh
 * every state alike; f_u = S^-1 f(y_0 + S u). Parameters PAR(1..5): zeta_a, zeta_y, zeta_t, mu_s,
 * V (wheelset_drive_rhs.h); PAR(11) is AUTO's period. PAR(12), PAR(13) (pvls): half peak-to-peak
 * of the rebound x (m) and of the twist u (rad) over the stored mesh of a periodic solution.
 * The case comes from the environment: WHEELSET_AUTO_UNDAMPED (0/1), WHEELSET_AUTO_MU (<= 0 or
 * unset: the static friction of the nominal adhesion limit), WHEELSET_AUTO_KAPPA (default 2), and
 * the start's damping WHEELSET_AUTO_ZETA_A, _ZETA_Y, _ZETA_T (default: the case's). */

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "auto_f2c.h"
#include "wheelset_drive_rhs.h"

static wheelset_drive_case drive_case;
static pthread_once_t drive_once = PTHREAD_ONCE_INIT;

static double env_number(const char* name, double fallback) {
  const char* v = getenv(name);
  return v && *v ? atof(v) : fallback;
}

static void drive_setup(void) {
  const int undamped = (int)env_number("WHEELSET_AUTO_UNDAMPED", 0.0);
  const double mu = env_number("WHEELSET_AUTO_MU", 0.0);
  const double kappa = env_number("WHEELSET_AUTO_KAPPA", 2.0);
  if (wheelset_drive_setup(undamped, mu, kappa, &drive_case) != 0) {
    fprintf(stderr, "drive.c: the case could not be set up\n");
    exit(1);
  }
}

/* f = S^-1 f(y_0 + S u, par); with ijac >= 1 also df/du = S^-1 J S. */
static void scaled_rhs(const doublereal* u, const doublereal* par, doublereal* f, doublereal* dfdu) {
  double y[WHEELSET_DRIVE_STATES], dy[WHEELSET_DRIVE_STATES], jac[WHEELSET_DRIVE_STATES * WHEELSET_DRIVE_STATES];
  const double* s = drive_case.scale;
  int i, j;
  pthread_once(&drive_once, drive_setup);
  for (i = 0; i < WHEELSET_DRIVE_STATES; ++i) y[i] = drive_case.equilibrium[i] + s[i] * u[i];
  if (wheelset_drive_rhs(par, y, dy, dfdu ? jac : NULL) != 0) exit(1);
  for (i = 0; i < WHEELSET_DRIVE_STATES; ++i) f[i] = dy[i] / s[i];
  if (dfdu)
    for (j = 0; j < WHEELSET_DRIVE_STATES; ++j)
      for (i = 0; i < WHEELSET_DRIVE_STATES; ++i)
        dfdu[i + WHEELSET_DRIVE_STATES * j] = jac[i + WHEELSET_DRIVE_STATES * j] * s[j] / s[i];
}

int func(integer ndim, const doublereal* u, const integer* icp, const doublereal* par, integer ijac, doublereal* f,
         doublereal* dfdu, doublereal* dfdp) {
  int i, k;
  (void)icp;
  if (ndim != WHEELSET_DRIVE_STATES) {
    fprintf(stderr, "drive.c: NDIM must be %d\n", WHEELSET_DRIVE_STATES);
    exit(1);
  }
  scaled_rhs(u, par, f, ijac >= 1 ? dfdu : NULL);
  if (ijac >= 2) {
    /* df/dPAR(k), k = 1..5: central differences (the model is rebuilt per parameter vector; the
     * shim extends it to negative damping: wheelset_drive_rhs.h). */
    for (k = 0; k < WHEELSET_DRIVE_PARAMETERS; ++k) {
      double p[WHEELSET_DRIVE_PARAMETERS], fp[WHEELSET_DRIVE_STATES], fm[WHEELSET_DRIVE_STATES];
      const double h = 1e-6 * (1.0 + fabs(par[k]));
      for (i = 0; i < WHEELSET_DRIVE_PARAMETERS; ++i) p[i] = par[i];
      p[k] = par[k] + h;
      scaled_rhs(u, p, fp, NULL);
      p[k] = par[k] - h;
      scaled_rhs(u, p, fm, NULL);
      for (i = 0; i < WHEELSET_DRIVE_STATES; ++i) dfdp[i + ndim * k] = (fp[i] - fm[i]) / (2 * h);
    }
  }
  return 0;
}

int stpnt(integer ndim, doublereal t, doublereal* u, doublereal* par) {
  int i;
  (void)t;
  pthread_once(&drive_once, drive_setup);
  for (i = 0; i < WHEELSET_DRIVE_PARAMETERS; ++i) par[i] = drive_case.par[i];
  /* The case's damping unless the environment gives the start of a branch. */
  par[0] = env_number("WHEELSET_AUTO_ZETA_A", par[0]);
  par[1] = env_number("WHEELSET_AUTO_ZETA_Y", par[1]);
  par[2] = env_number("WHEELSET_AUTO_ZETA_T", par[2]);
  for (i = 0; i < ndim; ++i) u[i] = 0.0;
  return 0;
}

int bcnd(integer ndim, const doublereal* par, const integer* icp, integer nbc, const doublereal* u0,
         const doublereal* u1, integer ijac, doublereal* fb, doublereal* dbc) {
  return 0;
}

int icnd(integer ndim, const doublereal* par, const integer* icp, integer nint, const doublereal* u,
         const doublereal* uold, const doublereal* udot, const doublereal* upold, integer ijac, doublereal* fi,
         doublereal* dint) {
  return 0;
}

int fopt(integer ndim, const doublereal* u, const integer* icp, const doublereal* par, integer ijac, doublereal* fs,
         doublereal* dfdu, doublereal* dfdp) {
  return 0;
}

int pvls(integer ndim, const doublereal* u, doublereal* par) {
  pthread_once(&drive_once, drive_setup);
  /* getp's MAX/MIN run over the stored mesh of a periodic solution (the state itself for an
   * equilibrium, whose amplitudes are then 0). */
  par[11] = 0.5 * (getp("MAX", 8, u) - getp("MIN", 8, u)) * drive_case.scale[7];
  par[12] = 0.5 * (getp("MAX", 1, u) - getp("MIN", 1, u)) * drive_case.scale[0];
  return 0;
}

/* Dormand–Prince 5(4) explicit Runge–Kutta pair with FSAL and 4th-order dense output.
 *
 * Tableau: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae",
 * J. Comput. Appl. Math. 6 (1980) 19–26; coefficients, error estimate and dense output
 * (subroutine CONTD5) exactly as in E. Hairer's code DOPRI5 (Hairer, Nørsett & Wanner,
 * Solving Ordinary Differential Equations I, 2nd ed., Springer 1993, §II.5 and §II.6).
 * The 5th-order solution is propagated (local extrapolation); the error estimate is the
 * difference to the embedded 4th-order solution.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "solver/ode_impl.h"

#include <math.h>

/* Nodes c_i. */
#define C2 (1.0 / 5.0)
#define C3 (3.0 / 10.0)
#define C4 (4.0 / 5.0)
#define C5 (8.0 / 9.0)
/* Coupling coefficients a_ij. */
#define A21 (1.0 / 5.0)
#define A31 (3.0 / 40.0)
#define A32 (9.0 / 40.0)
#define A41 (44.0 / 45.0)
#define A42 (-56.0 / 15.0)
#define A43 (32.0 / 9.0)
#define A51 (19372.0 / 6561.0)
#define A52 (-25360.0 / 2187.0)
#define A53 (64448.0 / 6561.0)
#define A54 (-212.0 / 729.0)
#define A61 (9017.0 / 3168.0)
#define A62 (-355.0 / 33.0)
#define A63 (46732.0 / 5247.0)
#define A64 (49.0 / 176.0)
#define A65 (-5103.0 / 18656.0)
/* 5th-order weights b_i (= a_7i, FSAL); b_2 = b_7 = 0. */
#define A71 (35.0 / 384.0)
#define A73 (500.0 / 1113.0)
#define A74 (125.0 / 192.0)
#define A75 (-2187.0 / 6784.0)
#define A76 (11.0 / 84.0)
/* Error coefficients e_i = b_i − b̂_i (DOPRI5 E1..E7). */
#define E1 (71.0 / 57600.0)
#define E3 (-71.0 / 16695.0)
#define E4 (71.0 / 1920.0)
#define E5 (-17253.0 / 339200.0)
#define E6 (22.0 / 525.0)
#define E7 (-1.0 / 40.0)
/* Dense output coefficients (DOPRI5 D1..D7, Shampine's 4th-order continuous extension). */
#define D1 (-12715105075.0 / 11282082432.0)
#define D3 (87487479700.0 / 32700410799.0)
#define D4 (-10690763975.0 / 1880347072.0)
#define D5 (701980252875.0 / 199316789632.0)
#define D6 (-1453857185.0 / 822651844.0)
#define D7 (69997945.0 / 29380423.0)

/* Step-size control: DOPRI5's defaults (control.c has the law). */
/** PI exponent of the previous error (DOPRI5 BETA = 0.04). */
#define DOPRI5_BETA 0.04
/** Weight of beta in alpha = 1/(q+1) − 0.75·beta (DOPRI5 EXPO1 = 0.2 − BETA·0.75). */
#define DOPRI5_BETA_WEIGHT 0.75
/** Safety factor on the optimal step (DOPRI5 SAFE = 0.9). */
#define DOPRI5_SAFETY 0.9
/** Smallest step ratio (DOPRI5 FAC1 = 0.2). */
#define DOPRI5_FACMIN 0.2
/** Largest step ratio (DOPRI5 FAC2 = 10). */
#define DOPRI5_FACMAX 10.0

enum { DOPRI5_STAGES = 7, DOPRI5_DENSE = 5 };
/** System size with its own unrolled copy of the step (the 4-state lumped gear model,
 *  y = [φ1, φ2, ω1, ω2], is most of the work of a sweep); other sizes use the loop. */
#define GD_DOPRI5_FIXED_DIM ((size_t)4)

/* The step for dimension n. Always inlined: dopri5_step calls it once with a literal
 * GD_DOPRI5_FIXED_DIM (the lumped gear model's 4 states), so that the compiler unrolls the
 * stage loops for that size, and once with the run-time dim. The arithmetic is the same
 * element by element in both (no reassociation), so results are bit-identical. */
static inline __attribute__((always_inline)) int
dopri5_step_n(const gd_ode_system *sys, size_t n, double t, double h, const double *y,
              double *const *k, double *ynew, double *ytmp, double rtol, double atol,
              double *err, unsigned long *nfev) {
  /* The vectors are distinct workspace blocks: restrict lets the compiler keep the stage
   * loops in registers / vectorise them. */
  const double *restrict k1 = k[0];
  double *restrict k2 = k[1], *restrict k3 = k[2], *restrict k4 = k[3], *restrict k5 = k[4],
                   *restrict k6 = k[5], *restrict k7 = k[6];
  const double *restrict y0 = y;
  double *restrict yt = ytmp;
  double *restrict yn = ynew;
  int rc;

  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A21 * k1[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C2 * h, yt, k2, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A31 * k1[i] + A32 * k2[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C3 * h, yt, k3, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C4 * h, yt, k4, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C5 * h, yt, k5, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
  }
  if ((rc = gd_ode_eval(sys, t + h, yt, k6, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yn[i] = y0[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
  }
  if ((rc = gd_ode_eval(sys, t + h, yn, k7, nfev)) != 0) {
    return rc;
  }

  /* Hairer's norm; `finite` stays 0 unless ynew has an Inf/NaN (0·Inf = NaN), which then
   * propagates into err so that the caller sees one non-finite number. */
  double sum = 0.0;
  double finite = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] +
                          E7 * k7[i]);
    const double ay = fabs(y0[i]), an = fabs(yn[i]);
    const double sk = atol + rtol * (ay > an ? ay : an); /* inline max: no libm call */
    const double q = e / sk;
    sum += q * q;
    finite += 0.0 * yn[i];
  }
  *err = sqrt(sum / (double)n) + finite;
  return 0;
}

static int
dopri5_step(const gd_ode_system *sys, double t, double h, const double *y,
                       double *const *k, double *ynew, double *ytmp, double rtol,
                       double atol, double *err, unsigned long *nfev) {
  if (sys->dim == GD_DOPRI5_FIXED_DIM) {
    return dopri5_step_n(sys, GD_DOPRI5_FIXED_DIM, t, h, y, k, ynew, ytmp, rtol, atol, err,
                         nfev);
  }
  return dopri5_step_n(sys, sys->dim, t, h, y, k, ynew, ytmp, rtol, atol, err, nfev);
}

static inline __attribute__((always_inline)) void
dopri5_dense_prepare_n(size_t n, double h, const double *y, const double *ynew,
                       double *const *k, double *cont) {
  const double *k1 = k[0], *k3 = k[2], *k4 = k[3], *k5 = k[4], *k6 = k[5], *k7 = k[6];
  double *r1 = cont, *r2 = cont + n, *r3 = cont + 2 * n, *r4 = cont + 3 * n,
         *r5 = cont + 4 * n;
  for (size_t i = 0; i < n; ++i) {
    const double ydiff = ynew[i] - y[i];
    const double bspl = h * k1[i] - ydiff;
    r1[i] = y[i];
    r2[i] = ydiff;
    r3[i] = bspl;
    r4[i] = ydiff - h * k7[i] - bspl;
    r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
  }
}

/* Shampine's interpolant needs no further rhs evaluations (dense_stages = 0). */
static int dopri5_dense_prepare(const gd_ode_system *sys, double t, double h, const double *y,
                                const double *ynew, double *const *k, double *ytmp,
                                double *cont, unsigned long *nfev) {
  (void)t;
  (void)ytmp;
  (void)nfev;
  const size_t n = sys->dim;
  if (n == GD_DOPRI5_FIXED_DIM) {
    dopri5_dense_prepare_n(GD_DOPRI5_FIXED_DIM, h, y, ynew, k, cont);
  } else {
    dopri5_dense_prepare_n(n, h, y, ynew, k, cont);
  }
  return 0;
}

static void dopri5_dense_eval(size_t n, const double *cont, double theta, double *yout) {
  const double theta1 = 1.0 - theta;
  const double *r1 = cont, *r2 = cont + n, *r3 = cont + 2 * n, *r4 = cont + 3 * n,
               *r5 = cont + 4 * n;
  for (size_t i = 0; i < n; ++i) {
    yout[i] = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
  }
}

const gd_ode_stepper_type gd_ode_stepper_dopri5 = {
    .name = "dopri5",
    .order = 5,
    .error_order = 4,
    .stages = DOPRI5_STAGES,
    .dense_stages = 0,
    .n_dense = DOPRI5_DENSE,
    .control = {.beta = DOPRI5_BETA,
                .beta_weight = DOPRI5_BETA_WEIGHT,
                .safety = DOPRI5_SAFETY,
                .facmin = DOPRI5_FACMIN,
                .facmax = DOPRI5_FACMAX},
    .step = dopri5_step,
    .dense_prepare = dopri5_dense_prepare,
    .dense_eval = dopri5_dense_eval,
};

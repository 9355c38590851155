/* Order of convergence of the steppers with fixed steps (src/solver/dopri5.c, dop853.c).
 * Closed forms: harmonic oscillator x = cos t and y' = −y + sin t (ode_test_problems.h).
 * Expected orders, dopri5: global error O(h^5) (Dormand & Prince 1980), local error of the
 * step O(h^6), local error of the dense output (Hairer's CONTD5, order 4) O(h^5), error
 * estimate O(h^5). dop853 (Hairer, Nørsett & Wanner I, §II.5 and the code DOP853): global
 * O(h^8), local O(h^9), dense output of order 7 (CONTD8): local O(h^8), error estimate
 * err5²/sqrt(err5² + 0.01 err3²) = O(h^8). Slopes of log(error) over log(h) within ±0.3.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "solver/ode_impl.h"
#include "unit/ode_test_problems.h"

/* Tolerance on a fitted slope (task specification). */
#define SLOPE_TOL 0.3
#define MAXDIM 2

typedef struct {
  const gd_ode_stepper_type *type;
  gd_ode_system sys;
  double y[MAXDIM], ynew[MAXDIM], ytmp[MAXDIM];
  double kbuf[GD_ODE_MAX_STAGES][MAXDIM];
  double *k[GD_ODE_MAX_STAGES];
  double cont[GD_ODE_MAX_DENSE * MAXDIM];
  double err;
  double tol; /* rtol = atol of the error estimate (the steps are fixed: it only scales err) */
  unsigned long nfev;
} fixed;

static void fixed_init_method(fixed *f, const char *method, gd_ode_system sys, double t0,
                              const double *y0) {
  memset(f, 0, sizeof *f);
  f->type = gd_ode_stepper_find(method);
  assert_non_null(f->type);
  f->tol = 1e-6;
  f->sys = sys;
  for (size_t s = 0; s < GD_ODE_MAX_STAGES; ++s) {
    f->k[s] = f->kbuf[s];
  }
  memcpy(f->y, y0, sys.dim * sizeof(double));
  assert_int_equal(sys.rhs(t0, f->y, f->k[0], sys.ctx), 0);
}

static void fixed_init(fixed *f, gd_ode_system sys, double t0, const double *y0) {
  fixed_init_method(f, "dopri5", sys, t0, y0);
}

/* One step of size h from (t, y); y <- ynew, k[0] <- f(t+h) (FSAL). Tolerances only scale
 * the error estimate, which is not used here. */
static void fixed_step(fixed *f, double t, double h, bool dense) {
  assert_int_equal(f->type->step(&f->sys, t, h, f->y, f->k, f->ynew, f->ytmp, f->tol, f->tol,
                                 &f->err, &f->nfev),
                   0);
  if (!(f->err <= 1.0)) {
    /* a stepper may leave the FSAL stage out of a trial it would reject (dop853); the
     * fixed-step runs accept every step, so it is made here (not counted in nfev) */
    assert_int_equal(f->sys.rhs(t + h, f->ynew, f->k[f->type->stages - 1], f->sys.ctx), 0);
  }
  if (dense) {
    assert_int_equal(f->type->dense_prepare(&f->sys, t, h, f->y, f->ynew, f->k, f->ytmp,
                                            f->cont, &f->nfev),
                     0);
  }
  memcpy(f->y, f->ynew, f->sys.dim * sizeof(double));
  double *tmp = f->k[0];
  f->k[0] = f->k[f->type->stages - 1];
  f->k[f->type->stages - 1] = tmp;
}

/* n equal steps from (0, y0) to t_end. With mid_exact, also the dense output at each
 * mid-step: returns its largest error in the first component against mid_exact (else 0). */
static double fixed_run(fixed *f, gd_ode_system sys, const double *y0, double t_end, unsigned n,
                        double (*mid_exact)(double t)) {
  fixed_init(f, sys, 0.0, y0);
  const double h = t_end / n;
  double emax = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    fixed_step(f, i * h, h, mid_exact != NULL);
    if (mid_exact != NULL) {
      double ym[MAXDIM];
      f->type->dense_eval(sys.dim, f->cont, 0.5, ym);
      emax = fmax(emax, fabs(ym[0] - mid_exact((i + 0.5) * h)));
    }
  }
  return emax;
}

/* One step of size h from the oscillator's (ω = 1) exact state at t0, returned in y0. */
static void fixed_osc_step(fixed *f, osc_ctx *c, double t0, double h, bool dense, double *y0) {
  const gd_ode_system sys = {.dim = 2, .rhs = osc_rhs, .ctx = c};
  osc_exact(1.0, t0, y0);
  fixed_init(f, sys, t0, y0);
  fixed_step(f, t0, h, dense);
}

/* y' = −y + sin t from y(0) = 1 to t = 5 s with 10, 20, 40, 80 fixed steps: the step sizes
 * into hs, and into es the error at the end or (dense_mid) the largest dense-output error at
 * the mid-steps. */
#define LIN_T_END 5.0 /* s */
static void lin_fixed_errors(bool dense_mid, double hs[4], double es[4]) {
  const gd_ode_system sys = {.dim = 1, .rhs = lin_rhs};
  const unsigned steps[] = {10, 20, 40, 80};
  const double y0[1] = {1.0};
  for (size_t j = 0; j < 4; ++j) {
    fixed f;
    const double e_mid = fixed_run(&f, sys, y0, LIN_T_END, steps[j], dense_mid ? lin_exact : NULL);
    hs[j] = LIN_T_END / steps[j];
    es[j] = dense_mid ? e_mid : fabs(f.y[0] - lin_exact(LIN_T_END));
  }
}

static void test_table(void **state) {
  (void)state;
  const gd_ode_stepper_type *t = gd_ode_stepper_find(NULL);
  assert_non_null(t);
  assert_string_equal(t->name, "dopri5");
  assert_ptr_equal(gd_ode_stepper_find("dopri5"), t);
  assert_null(gd_ode_stepper_find("rk4-unknown"));
  assert_int_equal(t->order, 5);
  assert_int_equal(t->error_order, 4);
  const gd_ode_stepper_type *d = gd_ode_stepper_find("dop853");
  assert_non_null(d);
  assert_string_equal(d->name, "dop853");
  assert_int_equal(d->order, 8);
  assert_int_equal(d->error_order, 7);
  /* every stepper fits the fixed-size arrays of the workspace */
  const char *names[] = {"dopri5", "dop853"};
  for (size_t i = 0; i < 2; ++i) {
    const gd_ode_stepper_type *s = gd_ode_stepper_find(names[i]);
    assert_true(s->stages + s->dense_stages <= GD_ODE_MAX_STAGES);
    assert_true(s->n_dense <= GD_ODE_MAX_DENSE);
  }
  /* the list for error messages names exactly the table, in order */
  assert_string_equal(gd_ode_stepper_names(), "dopri5, dop853");
}

/* Global error at t = 10 for the oscillator (both components) with N fixed steps. */
static void test_global_order_oscillator(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_system sys = {.dim = 2, .rhs = osc_rhs, .ctx = &c};
  const double t_end = 10.0; /* s */
  const unsigned steps[] = {20, 40, 80, 160};
  double hs[4], es[4];
  for (size_t j = 0; j < 4; ++j) {
    fixed f;
    fixed_run(&f, sys, osc_y0, t_end, steps[j], NULL);
    double ex[2];
    osc_exact(1.0, t_end, ex);
    hs[j] = t_end / steps[j];
    es[j] = fmax(fabs(f.y[0] - ex[0]), fabs(f.y[1] - ex[1]));
  }
  const double slope = loglog_slope(hs, es, 4);
  print_message("oscillator global errors %.3e %.3e %.3e %.3e, slope %.3f\n", es[0], es[1],
                es[2], es[3], slope);
  assert_true(fabs(slope - 5.0) <= SLOPE_TOL);
}

static void test_global_order_linear(void **state) {
  (void)state;
  double hs[4], es[4];
  lin_fixed_errors(false, hs, es);
  const double slope = loglog_slope(hs, es, 4);
  print_message("y'=-y+sin t global errors %.3e %.3e %.3e %.3e, slope %.3f\n", es[0], es[1],
                es[2], es[3], slope);
  assert_true(fabs(slope - 5.0) <= SLOPE_TOL);
}

/* Local errors of one step from the exact state at t0 = 0.3: the step (slope 6) and the
 * dense output at mid-step (order-4 interpolant: slope 5). */
static void test_local_and_dense_order(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  const double t0 = 0.3; /* s */
  const double hlist[] = {0.4, 0.2, 0.1, 0.05};
  double es[4], ed[4];
  for (size_t j = 0; j < 4; ++j) {
    const double h = hlist[j];
    double y0[2], ex[2], ym[2];
    fixed f;
    fixed_osc_step(&f, &c, t0, h, true, y0);
    osc_exact(1.0, t0 + h, ex);
    es[j] = fmax(fabs(f.y[0] - ex[0]), fabs(f.y[1] - ex[1]));
    f.type->dense_eval(2, f.cont, 0.5, ym);
    osc_exact(1.0, t0 + 0.5 * h, ex);
    ed[j] = fmax(fabs(ym[0] - ex[0]), fabs(ym[1] - ex[1]));
    /* The interpolant reproduces both ends: theta = 0 and 1 (to rounding). */
    f.type->dense_eval(2, f.cont, 1.0, ym);
    assert_true(fabs(ym[0] - f.y[0]) <= 4 * DBL_EPSILON);
    f.type->dense_eval(2, f.cont, 0.0, ym);
    assert_true(fabs(ym[0] - y0[0]) <= 4 * DBL_EPSILON);
  }
  const double s_step = loglog_slope(hlist, es, 4);
  const double s_dense = loglog_slope(hlist, ed, 4);
  print_message("local step errors %.3e .. %.3e slope %.3f; dense mid-step %.3e .. %.3e "
                "slope %.3f\n",
                es[0], es[3], s_step, ed[0], ed[3], s_dense);
  assert_true(fabs(s_step - 6.0) <= SLOPE_TOL);
  assert_true(fabs(s_dense - 5.0) <= SLOPE_TOL);
}

/* Global error of the dense output at mid-step points along a fixed-step run: the local
 * interpolation error O(h^5) and the global error O(h^5) add up to O(h^5). */
static void test_dense_global_order(void **state) {
  (void)state;
  double hs[4], es[4];
  lin_fixed_errors(true, hs, es);
  const double slope = loglog_slope(hs, es, 4);
  print_message("dense mid-step global max errors %.3e .. %.3e, slope %.3f\n", es[0], es[3],
                slope);
  assert_true(slope >= 4.0 - SLOPE_TOL && slope <= 5.0 + SLOPE_TOL);
}

/* The embedded estimate is of order 4: local estimate ~ h^5 (slope 5). */
static void test_error_estimate_order(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  const double hlist[] = {0.4, 0.2, 0.1, 0.05};
  double es[4];
  for (size_t j = 0; j < 4; ++j) {
    double y0[2];
    fixed f;
    fixed_osc_step(&f, &c, 0.3, hlist[j], false, y0);
    es[j] = f.err;
    assert_int_equal(f.nfev, 6); /* FSAL: 6 new evaluations per step */
  }
  const double slope = loglog_slope(hlist, es, 4);
  print_message("error estimate slope %.3f\n", slope);
  assert_true(fabs(slope - 5.0) <= SLOPE_TOL);
}

/* ---- dop853 ---- */

/* Global error at t = 10 for the oscillator with N fixed steps: slope 8. Step counts chosen
 * so that the errors (1e-6 .. 1e-10) stay well above rounding (~1e-14 over 100 steps). */
static void test_dop853_global_order_oscillator(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_system sys = {.dim = 2, .rhs = osc_rhs, .ctx = &c};
  const double t_end = 10.0; /* s */
  const unsigned steps[] = {10, 14, 20, 28};
  double hs[4], es[4];
  for (size_t j = 0; j < 4; ++j) {
    fixed f;
    const double y0[2] = {1.0, 0.0};
    fixed_init_method(&f, "dop853", sys, 0.0, y0);
    const double h = t_end / steps[j];
    for (unsigned i = 0; i < steps[j]; ++i) {
      fixed_step(&f, i * h, h, false);
    }
    double ex[2];
    osc_exact(1.0, t_end, ex);
    hs[j] = h;
    es[j] = fmax(fabs(f.y[0] - ex[0]), fabs(f.y[1] - ex[1]));
  }
  const double slope = loglog_slope(hs, es, 4);
  print_message("dop853 oscillator global errors %.3e %.3e %.3e %.3e, slope %.3f\n", es[0],
                es[1], es[2], es[3], slope);
  assert_true(fabs(slope - 8.0) <= SLOPE_TOL);
}

static void test_dop853_global_order_linear(void **state) {
  (void)state;
  gd_ode_system sys = {.dim = 1, .rhs = lin_rhs};
  /* t_end = 3 s: at 5 s the global error changes sign between 6 and 9 steps (two error
   * terms of similar size), which spoils a 4-point fit there */
  const double t_end = 3.0; /* s */
  const unsigned steps[] = {4, 6, 9, 13};
  double hs[4], es[4];
  for (size_t j = 0; j < 4; ++j) {
    fixed f;
    const double y0[1] = {1.0};
    fixed_init_method(&f, "dop853", sys, 0.0, y0);
    const double h = t_end / steps[j];
    for (unsigned i = 0; i < steps[j]; ++i) {
      fixed_step(&f, i * h, h, false);
    }
    hs[j] = h;
    es[j] = fabs(f.y[0] - lin_exact(t_end));
  }
  const double slope = loglog_slope(hs, es, 4);
  print_message("dop853 y'=-y+sin t global errors %.3e %.3e %.3e %.3e, slope %.3f\n", es[0],
                es[1], es[2], es[3], slope);
  assert_true(fabs(slope - 8.0) <= SLOPE_TOL);
}

/* One step from the exact state at t0 = 0.3: local error of the step (slope 9), of the
 * dense output at θ = 0.5 and 0.3 (order-7 interpolant: slope 8), the interpolant's ends,
 * the error estimate (slope 8) and the evaluation counts: 12 per accepted step (11 stages
 * + FSAL), 3 more for the dense output. */
static void test_dop853_local_dense_and_estimate(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_system sys = {.dim = 2, .rhs = osc_rhs, .ctx = &c};
  const double t0 = 0.3; /* s */
  const double hlist[] = {0.8, 0.6, 0.4, 0.3};
  const double thetas[] = {0.5, 0.3};
  double es[4], ed[2][4], ee[4];
  for (size_t j = 0; j < 4; ++j) {
    const double h = hlist[j];
    double y0[2], ex[2], ym[2];
    osc_exact(1.0, t0, y0);
    fixed f;
    fixed_init_method(&f, "dop853", sys, t0, y0);
    f.tol = 1.0; /* every step accepted: the stepper itself evaluates the FSAL stage */
    fixed_step(&f, t0, h, true);
    assert_true(f.err <= 1.0);
    assert_int_equal(f.nfev, 12 + 3);
    ee[j] = f.err;
    osc_exact(1.0, t0 + h, ex);
    es[j] = fmax(fabs(f.y[0] - ex[0]), fabs(f.y[1] - ex[1]));
    for (size_t q = 0; q < 2; ++q) {
      f.type->dense_eval(2, f.cont, thetas[q], ym);
      osc_exact(1.0, t0 + thetas[q] * h, ex);
      ed[q][j] = fmax(fabs(ym[0] - ex[0]), fabs(ym[1] - ex[1]));
    }
    f.type->dense_eval(2, f.cont, 1.0, ym);
    assert_true(fabs(ym[0] - f.y[0]) <= 4 * DBL_EPSILON && fabs(ym[1] - f.y[1]) <= 4 * DBL_EPSILON);
    f.type->dense_eval(2, f.cont, 0.0, ym);
    assert_true(fabs(ym[0] - y0[0]) <= 4 * DBL_EPSILON && fabs(ym[1] - y0[1]) <= 4 * DBL_EPSILON);
  }
  const double s_step = loglog_slope(hlist, es, 4);
  const double s_d5 = loglog_slope(hlist, ed[0], 4);
  const double s_d3 = loglog_slope(hlist, ed[1], 4);
  const double s_err = loglog_slope(hlist, ee, 4);
  print_message("dop853 local step errors %.3e .. %.3e slope %.3f; dense θ=0.5 %.3e .. %.3e "
                "slope %.3f, θ=0.3 slope %.3f; estimate %.3e .. %.3e slope %.3f\n",
                es[0], es[3], s_step, ed[0][0], ed[0][3], s_d5, s_d3, ee[0], ee[3], s_err);
  assert_true(fabs(s_step - 9.0) <= SLOPE_TOL);
  assert_true(fabs(s_d5 - 8.0) <= SLOPE_TOL);
  assert_true(fabs(s_d3 - 8.0) <= SLOPE_TOL);
  assert_true(fabs(s_err - 8.0) <= SLOPE_TOL);
}

/* Dense output at mid-step points along a fixed-step run: local O(h^8) + global O(h^8). */
static void test_dop853_dense_global_order(void **state) {
  (void)state;
  gd_ode_system sys = {.dim = 1, .rhs = lin_rhs};
  const double t_end = 5.0; /* s */
  const unsigned steps[] = {4, 6, 8, 12};
  double hs[4], es[4];
  for (size_t j = 0; j < 4; ++j) {
    fixed f;
    const double y0[1] = {1.0};
    fixed_init_method(&f, "dop853", sys, 0.0, y0);
    const double h = t_end / steps[j];
    double emax = 0.0;
    for (unsigned i = 0; i < steps[j]; ++i) {
      fixed_step(&f, i * h, h, true);
      double ym;
      f.type->dense_eval(1, f.cont, 0.5, &ym);
      emax = fmax(emax, fabs(ym - lin_exact((i + 0.5) * h)));
    }
    hs[j] = h;
    es[j] = emax;
  }
  const double slope = loglog_slope(hs, es, 4);
  print_message("dop853 dense mid-step global max errors %.3e .. %.3e, slope %.3f\n", es[0],
                es[3], slope);
  assert_true(fabs(slope - 8.0) <= SLOPE_TOL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table),
      cmocka_unit_test(test_global_order_oscillator),
      cmocka_unit_test(test_global_order_linear),
      cmocka_unit_test(test_local_and_dense_order),
      cmocka_unit_test(test_dense_global_order),
      cmocka_unit_test(test_error_estimate_order),
      cmocka_unit_test(test_dop853_global_order_oscillator),
      cmocka_unit_test(test_dop853_global_order_linear),
      cmocka_unit_test(test_dop853_local_dense_and_estimate),
      cmocka_unit_test(test_dop853_dense_global_order),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

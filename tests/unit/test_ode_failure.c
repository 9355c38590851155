/* Numerical failures are reported with status and context (src/solver/evolve.c).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "unit/ode_test_problems.h"

/* y' = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1. */
static int blowup_rhs(double t, const double *y, double *f, void *ctx) {
  (void)t;
  (void)ctx;
  f[0] = y[0] * y[0];
  return 0;
}

/* Parses the number after "t = " in the message. */
static double message_time(const char *msg) {
  const char *p = strstr(msg, "t = ");
  assert_non_null(p);
  return strtod(p + 4, NULL);
}

static void test_blowup(void **state) {
  (void)state;
  const gd_ode_system sys = {.dim = 1, .rhs = blowup_rhs};
  const double y0 = 1.0;
  gd_ode *ode = ode_start(&sys, NULL, 0.0, &y0);
  gd_error err;
  gd_error_clear(&err);
  const gd_status s = gd_ode_advance(ode, 2.0, NULL, NULL, &err);
  print_message("blow-up: %s: %s (%lu steps, %lu rejected)\n", gd_status_name(s), err.message,
                gd_ode_get_stats(ode).steps_accepted, gd_ode_get_stats(ode).steps_rejected);
  assert_true(s == GD_ESTEP || s == GD_ENAN);
  assert_int_equal(err.status, s);
  assert_non_null(strstr(err.message, "t = "));
  assert_non_null(strstr(err.message, "h = "));
  assert_non_null(strstr(err.message, "state = ["));
  /* It fails at the singularity t = 1 of the closed form (the numerical solution's own
   * singularity is shifted by about its global error, ~rtol), with a huge state. */
  const double tf = message_time(err.message);
  assert_true(fabs(tf - 1.0) <= 1e-6);
  assert_true(fabs(gd_ode_time(ode) - 1.0) <= 1e-6);
  assert_true(gd_ode_state(ode)[0] > 1e6);
  gd_ode_destroy(&ode);
}

static int failing_rhs(double t, const double *y, double *f, void *ctx) {
  (void)y;
  (void)ctx;
  f[0] = 1.0;
  return t > 0.5 ? 7 : 0;
}

static void test_rhs_failure(void **state) {
  (void)state;
  const gd_ode_system sys = {.dim = 1, .rhs = failing_rhs};
  const double y0 = 0.0;
  gd_ode *ode = ode_start(&sys, NULL, 0.0, &y0);
  gd_error err;
  const gd_status s = gd_ode_advance(ode, 1.0, NULL, NULL, &err);
  assert_int_equal(s, GD_ERHS);
  assert_non_null(strstr(err.message, "returned 7"));
  assert_non_null(strstr(err.message, "t = "));
  assert_true(gd_ode_time(ode) <= 0.5);
  gd_ode_destroy(&ode);
}

static void test_max_steps(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_params p = gd_ode_params_default();
  p.max_steps = 20;
  gd_ode *ode = osc_start(&c, &p);
  gd_error err;
  assert_int_equal(gd_ode_advance(ode, 100.0, NULL, NULL, &err), GD_EMAXSTEPS);
  assert_non_null(strstr(err.message, "state = ["));
  assert_int_equal(gd_ode_get_stats(ode).steps_accepted + gd_ode_get_stats(ode).steps_rejected,
                   20);
  /* The limit is per call: the next call makes progress again. */
  const double t_before = gd_ode_time(ode);
  assert_int_equal(gd_ode_advance(ode, 100.0, NULL, NULL, &err), GD_EMAXSTEPS);
  assert_true(gd_ode_time(ode) > t_before);
  gd_ode_destroy(&ode);
}

/* f becomes NaN for y > 2 (y' = 1 from 0): trials past y = 2 are rejected down to h_min,
 * then GD_ENAN with the last good state. */
static int nan_rhs(double t, const double *y, double *f, void *ctx) {
  (void)t;
  (void)ctx;
  f[0] = y[0] > 2.0 ? NAN : 1.0;
  return 0;
}

static void test_nan(void **state) {
  (void)state;
  const gd_ode_system sys = {.dim = 1, .rhs = nan_rhs};
  const double y0 = 0.0;
  gd_ode *ode = ode_start(&sys, NULL, 0.0, &y0);
  gd_error err;
  const gd_status s = gd_ode_advance(ode, 5.0, NULL, NULL, &err);
  print_message("NaN: %s: %s\n", gd_status_name(s), err.message);
  assert_int_equal(s, GD_ENAN);
  assert_non_null(strstr(err.message, "state = ["));
  assert_true(fabs(gd_ode_time(ode) - 2.0) <= 1e-12);
  assert_true(isfinite(gd_ode_state(ode)[0]));
  /* A NaN initial state derivative is reported at once. */
  const double y_bad = 3.0;
  gd_ode_reset(ode, 0.0, &y_bad);
  assert_int_equal(gd_ode_advance(ode, 5.0, NULL, NULL, &err), GD_ENAN);
  gd_ode_destroy(&ode);
}

/* The same with dop853: its FSAL stage is evaluated only for an accepted trial, and a
 * non-finite value there rejects the step as well. */
static void test_nan_dop853(void **state) {
  (void)state;
  gd_ode_system sys = {.dim = 1, .rhs = nan_rhs};
  gd_ode_params p = gd_ode_params_default();
  p.method = "dop853";
  gd_ode *ode = NULL;
  gd_error err;
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_OK);
  const double y0 = 0.0;
  gd_ode_reset(ode, 0.0, &y0);
  const gd_status s = gd_ode_advance(ode, 5.0, NULL, NULL, &err);
  assert_int_equal(s, GD_ENAN);
  assert_true(fabs(gd_ode_time(ode) - 2.0) <= 1e-12);
  assert_true(isfinite(gd_ode_state(ode)[0]));
  gd_ode_destroy(&ode);
}

/* dop853's dense output evaluates the rhs (3 extra stages). A failure there cannot be
 * returned by gd_ode_dense (void): it gives NaN and gd_ode_advance returns GD_ERHS right
 * after the observer; in the event search it is returned at once. y' = 1, y(0) = 0. */
typedef struct {
  int fail; /* the next rhs call fails */
  int observed;
  double sample;
} dense_fail_ctx;

static int dense_fail_rhs(double t, const double *y, double *f, void *ctx) {
  (void)t;
  (void)y;
  const dense_fail_ctx *c = ctx;
  f[0] = 1.0;
  return c->fail ? 9 : 0;
}

static int dense_fail_observer(const gd_ode *ode, double t0, double t1, void *ctx) {
  dense_fail_ctx *c = ctx;
  if (++c->observed == 3) {
    c->fail = 1;
    double y;
    gd_ode_dense(ode, 0.5 * (t0 + t1), &y);
    c->sample = y;
  }
  return 0;
}

static int dense_fail_g(double t, const double *y, double *g, void *ctx) {
  (void)t;
  dense_fail_ctx *c = ctx;
  g[0] = y[0] - 0.5;
  if (y[0] > 0.5) {
    c->fail = 1; /* the crossing step's dense output (for the root search) fails */
  }
  return 0;
}

static void test_dense_rhs_failure_dop853(void **state) {
  (void)state;
  dense_fail_ctx c = {0};
  gd_ode_system sys = {.dim = 1, .rhs = dense_fail_rhs, .ctx = &c};
  gd_ode_params p = gd_ode_params_default();
  p.method = "dop853";
  p.h_max = 0.01;
  gd_ode *ode = NULL;
  gd_error err;
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_OK);
  const double y0 = 0.0;
  gd_ode_reset(ode, 0.0, &y0);
  gd_status s = gd_ode_advance(ode, 1.0, dense_fail_observer, &c, &err);
  assert_int_equal(s, GD_ERHS);
  assert_non_null(strstr(err.message, "returned 9 in the dense output"));
  assert_true(isnan(c.sample));
  assert_int_equal(c.observed, 3);
  /* reported once: the next call runs (and fails only if the rhs still does) */
  c.fail = 0;
  assert_int_equal(gd_ode_advance(ode, 0.1, NULL, NULL, &err), GD_OK);
  gd_ode_destroy(&ode);

  /* the event search */
  dense_fail_ctx e = {0};
  gd_ode_system sev = {
      .dim = 1, .n_events = 1, .rhs = dense_fail_rhs, .events = dense_fail_g, .ctx = &e};
  assert_int_equal(gd_ode_create(&sev, &p, &ode, &err), GD_OK);
  gd_ode_reset(ode, 0.0, &y0);
  s = gd_ode_advance(ode, 1.0, NULL, NULL, &err);
  assert_int_equal(s, GD_ERHS);
  assert_non_null(strstr(err.message, "returned 9 in the dense output"));
  assert_true(gd_ode_time(ode) < 0.5);
  gd_ode_destroy(&ode);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_blowup),
      cmocka_unit_test(test_rhs_failure),
      cmocka_unit_test(test_max_steps),
      cmocka_unit_test(test_nan),
      cmocka_unit_test(test_nan_dop853),
      cmocka_unit_test(test_dense_rhs_failure_dop853),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

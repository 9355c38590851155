/* Stop times, observer contract, parameters and handles (src/solver/evolve.c).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "unit/ode_test_problems.h"

typedef struct {
  double t_prev;
  int n;
  bool contiguous;
  double max_dense_err; /* dense output against x = cos t inside each interval */
  double min_len;
} obs_rec;

static int observe(const gd_ode *ode, double t0, double t1, void *ctx) {
  obs_rec *r = ctx;
  if (r->n > 0 && t0 != r->t_prev) {
    r->contiguous = false;
  }
  if (!(t1 > t0)) {
    r->contiguous = false;
  }
  r->t_prev = t1;
  r->n++;
  r->min_len = fmin(r->min_len, t1 - t0);
  for (int j = 0; j <= 4; ++j) {
    const double t = t0 + (t1 - t0) * j / 4.0;
    double y[2];
    gd_ode_dense(ode, t, y);
    r->max_dense_err = fmax(r->max_dense_err, fabs(y[0] - cos(t)));
  }
  /* At the end of the interval the dense output equals the state (to rounding). */
  double y1[2];
  gd_ode_dense(ode, t1, y1);
  const double *y = gd_ode_state(ode);
  if (fabs(y1[0] - y[0]) > 1e-14 || gd_ode_time(ode) != t1) {
    r->contiguous = false;
  }
  return 0;
}

/* Stop times that are not multiples of anything: time must equal t_stop exactly (==), and
 * the next call must not start with the sliver step used to hit t_stop. */
static void test_stop_times_exact(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_params p = gd_ode_params_default();
  p.rtol = 1e-10;
  p.atol = 1e-12;
  gd_ode *ode = osc_start(&c, &p);
  gd_error err;
  const double stops[] = {0.1, 0.1 + 1e-13, 0.3, 1.0 / 3.0, 2.718281828, 2.7182818281,
                          7.0, 9.87654321};
  obs_rec r = {.contiguous = true, .min_len = INFINITY};
  for (size_t i = 0; i < sizeof stops / sizeof stops[0]; ++i) {
    r.min_len = INFINITY;
    assert_int_equal(gd_ode_advance(ode, stops[i], observe, &r, &err), GD_OK);
    assert_true(gd_ode_time(ode) == stops[i]);
    double ex[2];
    osc_exact(1.0, stops[i], ex);
    assert_true(fabs(gd_ode_state(ode)[0] - ex[0]) <= 1e-8); /* 10·rtol·periods, loose */
  }
  assert_true(r.contiguous);
  assert_true(r.max_dense_err <= 1e-8);
  /* After the sliver 0.1 → 0.1 + 1e-13, the steps of the next call are normal again. */
  gd_ode_reset(ode, 0.0, osc_y0);
  assert_int_equal(gd_ode_advance(ode, 0.5, NULL, NULL, &err), GD_OK);
  assert_int_equal(gd_ode_advance(ode, 0.5 + 1e-13, NULL, NULL, &err), GD_OK);
  assert_true(gd_ode_time(ode) == 0.5 + 1e-13);
  gd_ode_stats_reset(ode);
  r.n = 0;
  r.min_len = INFINITY;
  assert_int_equal(gd_ode_advance(ode, 1.5, observe, &r, &err), GD_OK);
  const gd_ode_stats st = gd_ode_get_stats(ode);
  print_message("after sliver: %lu steps to 1.5, min step %.3g\n", st.steps_accepted,
                r.min_len);
  assert_true(r.min_len > 1e-3);
  assert_int_equal(st.steps_rejected, 0);
  /* t_stop == t: nothing to do; t_stop < t: invalid. */
  assert_int_equal(gd_ode_advance(ode, 1.5, NULL, NULL, &err), GD_OK);
  assert_int_equal(gd_ode_advance(ode, 1.0, NULL, NULL, &err), GD_EINVAL);
  assert_int_equal(err.status, GD_EINVAL);
  gd_ode_destroy(&ode);
}

/* Many stop times on a fine grid (like sampling at a fixed rate): all exact, and with
 * h_max the steps are bounded. */
static void test_stop_grid_and_hmax(void **state) {
  (void)state;
  gd_ode_params p = gd_ode_params_default();
  p.h_max = 0.01;
  gd_ode *ode = lin_start(&p);
  gd_error err;
  for (int i = 1; i <= 100; ++i) {
    const double ts = 0.037 * i;
    assert_int_equal(gd_ode_advance(ode, ts, NULL, NULL, &err), GD_OK);
    assert_true(gd_ode_time(ode) == ts);
    assert_true(gd_ode_last_step(ode) <= 0.01 * 1.01);
    assert_true(fabs(gd_ode_state(ode)[0] - lin_exact(ts)) <= 1e-9);
  }
  gd_ode_destroy(&ode);
}

static int stop_after_three(const gd_ode *ode, double t0, double t1, void *ctx) {
  (void)ode;
  (void)t0;
  (void)t1;
  int *n = ctx;
  return ++*n >= 3;
}

static void test_observer_stops(void **state) {
  (void)state;
  gd_ode *ode = lin_start(NULL);
  gd_error err;
  int n = 0;
  assert_int_equal(gd_ode_advance(ode, 10.0, stop_after_three, &n, &err), GD_OK);
  assert_int_equal(n, 3);
  assert_true(gd_ode_time(ode) < 10.0);
  assert_int_equal(gd_ode_get_stats(ode).steps_accepted, 3);
  /* Continuing reaches the stop time. */
  assert_int_equal(gd_ode_advance(ode, 10.0, NULL, NULL, &err), GD_OK);
  assert_true(gd_ode_time(ode) == 10.0);
  assert_true(fabs(gd_ode_state(ode)[0] - lin_exact(10.0)) <= 1e-7);
  gd_ode_destroy(&ode);
}

static void test_create_validation(void **state) {
  (void)state;
  gd_ode_system sys = {.dim = 1, .rhs = lin_rhs};
  gd_ode_params p = gd_ode_params_default();
  assert_string_equal(p.method, "dopri5");
  assert_true(p.rtol == 1e-8 && p.atol == 1e-12);
  gd_ode *ode = NULL;
  gd_error err;
  p.method = "euler-nope";
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_EINVAL);
  assert_non_null(strstr(err.message, "euler-nope"));
  assert_null(ode);
  p = gd_ode_params_default();
  p.rtol = -1.0;
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_EINVAL);
  p = gd_ode_params_default();
  p.rtol = 0.0;
  p.atol = 0.0;
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_EINVAL);
  p = gd_ode_params_default();
  p.method = NULL; /* NULL = dopri5 */
  gd_ode_system bad = {.dim = 0, .rhs = lin_rhs};
  assert_int_equal(gd_ode_create(&bad, &p, &ode, &err), GD_EINVAL);
  gd_ode_system noev = {.dim = 1, .rhs = lin_rhs, .n_events = 1};
  assert_int_equal(gd_ode_create(&noev, &p, &ode, &err), GD_EINVAL);
  assert_int_equal(gd_ode_create(&sys, &p, &ode, &err), GD_OK);
  assert_non_null(ode);
  const double ybad = NAN;
  assert_int_equal(gd_ode_reset(ode, 0.0, &ybad), GD_EINVAL);
  gd_ode_destroy(&ode);
  assert_null(ode);
  gd_ode_destroy(&ode); /* NULL-safe */
  gd_ode_destroy(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stop_times_exact),
      cmocka_unit_test(test_stop_grid_and_hmax),
      cmocka_unit_test(test_observer_stops),
      cmocka_unit_test(test_create_validation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Adaptive integration (src/solver/evolve.c, control.c): tolerance proportionality, accuracy
 * against closed forms, rejected steps at a sharp feature, step-size memory.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "unit/ode_test_problems.h"

#define PI 3.14159265358979323846
#define TWO_PI (2.0 * PI)

/* Harmonic oscillator over 10 periods at rtol: max-norm error at t_end (amplitude 1). */
static double osc_error(double rtol, double periods, gd_ode_stats *stats) {
  osc_ctx c = {.omega = 1.0};
  gd_ode_params p = gd_ode_params_default();
  p.rtol = rtol;
  p.atol = rtol; /* states are O(1) */
  gd_ode *ode = osc_start(&c, &p);
  gd_error err;
  const double t_end = periods * TWO_PI;
  assert_int_equal(gd_ode_advance(ode, t_end, NULL, NULL, &err), GD_OK);
  assert_true(gd_ode_time(ode) == t_end);
  double ex[2];
  osc_exact(1.0, t_end, ex);
  const double *y = gd_ode_state(ode);
  const double e = fmax(fabs(y[0] - ex[0]), fabs(y[1] - ex[1]));
  *stats = gd_ode_get_stats(ode);
  assert_true(stats->rhs_evals == c.calls);
  gd_ode_destroy(&ode);
  assert_null(ode);
  return e;
}

/* Error-per-step control with local extrapolation: global error ∝ tol (Hairer, Nørsett &
 * Wanner I, §II.4, "tolerance proportionality"). The phase error of the oscillator grows
 * linearly in time: measured 1.9–2.0·rtol per period (17–19·rtol after 10 periods), so the
 * bounds are 10·rtol after one period and 25·rtol after ten. */
static void test_tolerance_proportionality(void **state) {
  (void)state;
  const double rtols[] = {1e-5, 1e-7, 1e-9, 1e-11};
  double es[4];
  for (size_t j = 0; j < 4; ++j) {
    gd_ode_stats st;
    const double e1 = osc_error(rtols[j], 1.0, &st);
    es[j] = osc_error(rtols[j], 10.0, &st);
    print_message("rtol %.0e: error after 1 period %.2f rtol, after 10 %.3e (%.2f rtol), %lu "
                  "steps, %lu rejected, %lu f\n",
                  rtols[j], e1 / rtols[j], es[j], es[j] / rtols[j], st.steps_accepted,
                  st.steps_rejected, st.rhs_evals);
    assert_true(e1 <= 10.0 * rtols[j]);
    assert_true(es[j] <= 25.0 * rtols[j]);
  }
  const double slope = loglog_slope(rtols, es, 4);
  print_message("error vs rtol slope %.3f\n", slope);
  assert_true(slope > 0.8 && slope < 1.2);
}

/* Same run as Hairer's DOPRI5 code: an independent pure-Python transcription of dopri5.f
 * (HINIT + the DOPCOR step loop, tests/unit/ode_dopri5_ref.py) gives for the oscillator
 * over 10 periods at rtol = atol: 1e-5 → 154 steps, 926 f, error 1.72751798e-4;
 * 1e-7 → 389, 2336, 1.93628363e-6; 1e-9 → 979, 5876, 1.93765872e-8; 0 rejected. Same
 * step sequence ⇒ identical counts, errors equal to rounding. */
static void test_matches_hairer_dopri5(void **state) {
  (void)state;
  const double rtols[] = {1e-5, 1e-7, 1e-9};
  const unsigned long steps[] = {154, 389, 979};
  const unsigned long nfev[] = {926, 2336, 5876};
  const double errs[] = {1.72751798e-4, 1.93628363e-6, 1.93765872e-8};
  for (size_t j = 0; j < 3; ++j) {
    gd_ode_stats st;
    const double e = osc_error(rtols[j], 10.0, &st);
    assert_int_equal(st.steps_accepted, steps[j]);
    assert_int_equal(st.steps_rejected, 0);
    assert_int_equal(st.rhs_evals, nfev[j]);
    assert_true(fabs(e - errs[j]) <= 1e-4 * errs[j]); /* rounding (order of sums, FMA) */
  }
}

/* y' = A exp(−((t − tc)/w)²): a narrow pulse after a quiet stretch; the step grown over
 * the quiet part must be rejected at the pulse. Exact: y = y0 + A w √π/2 (erf((t−tc)/w) +
 * erf(tc/w)). The final value checks that rejected trials leave the state untouched. */
typedef struct {
  double amp, tc, w;
} pulse_ctx;

static int pulse_rhs(double t, const double *y, double *f, void *ctx) {
  (void)y;
  const pulse_ctx *c = ctx;
  const double u = (t - c->tc) / c->w;
  f[0] = c->amp * exp(-u * u);
  f[1] = -y[1]; /* a second, smooth component: y1 = e^(−t) */
  return 0;
}

static void test_rejections_keep_state(void **state) {
  (void)state;
  pulse_ctx c = {.amp = 1.0, .tc = 5.0, .w = 1e-2};
  const gd_ode_system sys = {.dim = 2, .rhs = pulse_rhs, .ctx = &c};
  gd_ode_params p = gd_ode_params_default();
  p.rtol = 1e-9;
  p.atol = 1e-12;
  const double y0[2] = {0.0, 1.0};
  gd_ode *ode = ode_start(&sys, &p, 0.0, y0);
  gd_error err;
  const double t_end = 10.0;
  assert_int_equal(gd_ode_advance(ode, t_end, NULL, NULL, &err), GD_OK);
  const gd_ode_stats st = gd_ode_get_stats(ode);
  const double exact0 = c.amp * c.w * sqrt(PI) / 2.0 *
                        (erf((t_end - c.tc) / c.w) + erf(c.tc / c.w));
  const double *y = gd_ode_state(ode);
  print_message("pulse: %lu accepted, %lu rejected; y0 error %.3e (exact %.12g), y1 error "
                "%.3e\n",
                st.steps_accepted, st.steps_rejected, fabs(y[0] - exact0), exact0,
                fabs(y[1] - exp(-t_end)));
  assert_true(st.steps_rejected > 0);
  /* Accuracy at the end: within 10·rtol relative (task spec) + atol-scale. */
  assert_true(fabs(y[0] - exact0) <= 10.0 * p.rtol * fabs(exact0));
  assert_true(fabs(y[1] - exp(-t_end)) <= 10.0 * p.rtol * exp(-t_end) + 10.0 * p.atol);
  gd_ode_destroy(&ode);
}

/* Step-size memory: a second advance continues with the previous proposal (not hinit),
 * and gd_ode_forget_step makes it start with h_init again. */
typedef struct {
  double first;
  int n;
} first_step;

static int rec_first(const gd_ode *ode, double t0, double t1, void *ctx) {
  (void)ode;
  first_step *f = ctx;
  if (f->n++ == 0) {
    f->first = t1 - t0;
  }
  return 0;
}

static void test_step_memory_and_h_init(void **state) {
  (void)state;
  osc_ctx c = {.omega = 1.0};
  gd_ode_params p = gd_ode_params_default();
  p.rtol = 1e-8;
  p.h_init = 1e-5;
  p.h_max = 0.05;
  gd_ode *ode = osc_start(&c, &p);
  gd_error err;
  first_step f = {0};
  assert_int_equal(gd_ode_advance(ode, 3.0, rec_first, &f, &err), GD_OK);
  assert_true(f.first == 1e-5); /* the given h_init, exactly */
  assert_true(gd_ode_last_step(ode) <= p.h_max);
  f.n = 0;
  assert_int_equal(gd_ode_advance(ode, 6.0, rec_first, &f, &err), GD_OK);
  assert_true(f.first > 0.01); /* continued with the remembered step (h_max = 0.05) */
  /* reset keeps the step, forget_step drops it */
  gd_ode_reset(ode, 0.0, osc_y0);
  f.n = 0;
  assert_int_equal(gd_ode_advance(ode, 1.0, rec_first, &f, &err), GD_OK);
  assert_true(f.first > 0.01);
  gd_ode_reset(ode, 0.0, osc_y0);
  gd_ode_forget_step(ode);
  f.n = 0;
  assert_int_equal(gd_ode_advance(ode, 1.0, rec_first, &f, &err), GD_OK);
  assert_true(f.first == 1e-5);
  gd_ode_destroy(&ode);
}

/* Automatic initial step (Hairer's estimate): for the oscillator at rtol = atol = 1e-6,
 * HINIT gives h = min(100·h0, (0.01/‖f'‖)^(1/5)) with ‖·‖ scaled by sk = 1e-6(1+|y|); the
 * first step must then be accepted (no rejection at start). */
static void test_hinit_first_step_accepted(void **state) {
  (void)state;
  osc_ctx c = {.omega = 10.0};
  gd_ode_params p = gd_ode_params_default();
  p.rtol = 1e-6;
  p.atol = 1e-6;
  p.max_steps = 1;
  gd_ode *ode = osc_start(&c, &p);
  gd_error err;
  first_step f = {0};
  const gd_status s = gd_ode_advance(ode, 1.0, rec_first, &f, &err);
  assert_int_equal(s, GD_EMAXSTEPS);
  assert_int_equal(f.n, 1);
  const gd_ode_stats st = gd_ode_get_stats(ode);
  assert_int_equal(st.steps_accepted, 1);
  assert_int_equal(st.steps_rejected, 0);
  /* Hand-computed HINIT: dnf = (0/1e-6... )²: f0 = (0, -100), sk = (2e-6, 1e-6):
   * dny = 0.25e12, dnf = 1e16 → h0 = 0.01·sqrt(dny/dnf) = 5e-5 s; y1 = y0 + h0 f0 →
   * f1 − f0 = (−5e-3, 0) → der2 = ‖(−5e-3/2e-6, 0)‖/h0 = 2500/5e-5 = 5e7;
   * der12 = max(5e7, 1e8) = 1e8 → h1 = (1e-10)^(1/5) = 1e-2; h = min(100 h0, h1) = 5e-3. */
  assert_true(fabs(f.first - 5e-3) <= 1e-12);
  gd_ode_destroy(&ode);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tolerance_proportionality),
      cmocka_unit_test(test_matches_hairer_dopri5),
      cmocka_unit_test(test_rejections_keep_state),
      cmocka_unit_test(test_step_memory_and_h_init),
      cmocka_unit_test(test_hinit_first_step_accepted),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

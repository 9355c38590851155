/* Physics checks through the whole model on the paper's Table-1 pair (Temis et al. 2015).
 *
 * 1. Quasi-static limit: with zero transmission error and a mesh stiffness whose changes are
 *    slow compared with the natural period, K_v -> 1 as the speed -> 0 (the mesh force then
 *    follows F_s; e.g. Özgüven & Houser 1988, J. Sound Vib. 121, "dynamic factor tends to
 *    unity at low speed"). Checked at decreasing speeds: K_v - 1 decreases and is < 2 % at
 *    10 rpm.
 * 2. Nonlinear resonance (the paper's Fig. 4 and Kahraman & Singh 1990, Fig. 5): around the
 *    main resonance the up and down sweeps differ (hysteresis with a jump), and the teeth
 *    lose contact there. This is a regression with tolerances on the *kind* of behaviour,
 *    not on today's numbers: at least one jump is detected, the up/down difference exceeds
 *    10 % somewhere in 0.7…1.3 × the main resonance, contact loss occurs, and far from
 *    resonance (0.3 ×) up and down agree to 2 %.
 * 3. Regression: the default up sweep with the rectangular ISO stiffness (ramp 0) once lost a
 *    contact re-entry inside one step at 4080 rpm (a dip of x below 0 shorter than a step):
 *    the mode stayed "loss" while x grew, K_v came out 0 and DTE 11 m. Now the run must
 *    finish (the steady-state runner also fails loudly on such an inconsistency), with
 *    every K_v in a physical range and every DTE below 1 mm.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "test_support.h"

static void test_low_speed_limit(void **state) {
  (void)state;
  gd_model_params mp = gd_test_model_params();
  mp.te_amplitude = 0.0;
  gd_test_case c;
  gd_test_paper_case(&c, GD_TEST_RAMP, &mp);
  const double rpm[] = {200.0, 50.0, 10.0};
  double prev = INFINITY;
  for (size_t i = 0; i < sizeof rpm / sizeof rpm[0]; ++i) {
    double y[GD_MODEL_DIM];
    const gd_point pt = gd_test_steady_point(c.model, rpm[i], 20, 10, NULL, NULL, y);
    print_message("%6.1f rpm: Kv = %.6f\n", rpm[i], pt.dynamic_factor);
    assert_true(pt.dynamic_factor >= 1.0 - 1e-6);
    assert_true(pt.dynamic_factor - 1.0 <= prev + 1e-9);
    prev = pt.dynamic_factor - 1.0;
  }
  assert_true(prev < 0.02);
  gd_test_case_free(&c);
}

static void test_resonance_hysteresis(void **state) {
  (void)state;
  const gd_model_params mp = gd_test_model_params();
  gd_test_case c;
  gd_test_paper_case(&c, GD_TEST_RAMP, &mp);
  const double w0 = gd_model_main_resonance_speed(c.model);
  gd_sweep_params p = gd_sweep_params_default();
  p.from_speed = 0.3 * w0;
  p.to_speed = 1.3 * w0;
  p.points = 41;
  p.steady.settle_cycles = 100;
  p.steady.record_cycles = 30;
  gd_sweep_result *r = gd_test_sweep(c.model, &p);
  double max_diff = 0.0, max_loss = 0.0, kv_max = 0.0;
  for (unsigned i = 0; i < r->n; ++i) {
    const double a = r->up[i].dynamic_factor, b = r->down[i].dynamic_factor;
    const double w = r->up[i].pinion_speed;
    if (w >= 0.7 * w0) {
      max_diff = fmax(max_diff, fabs(a - b) / fmax(a, b));
    }
    max_loss = fmax(max_loss, fmax(r->up[i].contact_loss_fraction, r->down[i].contact_loss_fraction));
    kv_max = fmax(kv_max, fmax(a, b));
  }
  const double far = fabs(r->up[0].dynamic_factor - r->down[0].dynamic_factor) /
                     r->up[0].dynamic_factor;
  print_message("max up/down difference %.3f, max contact loss %.3f, Kv max %.3f, jumps %zu, "
                "difference at 0.3x %.4f\n",
                max_diff, max_loss, kv_max, r->n_jumps, far);
  assert_true(max_diff > 0.10);
  assert_true(max_loss > 0.0);
  assert_true(r->n_jumps >= 1);
  assert_true(far < 0.02);
  assert_true(kv_max > 1.3);
  gd_sweep_result_destroy(&r);
  gd_test_case_free(&c);
}

static void test_full_sweep_rectangular(void **state) {
  (void)state;
  const gd_model_params mp = gd_test_model_params();
  gd_test_case c;
  gd_test_paper_case(&c, 0.0, &mp);
  gd_sweep_params p = gd_sweep_params_default(); /* 100…9000 rpm, 200 points, 200 + 100 */
  p.down = 0;
  gd_sweep_result *r = gd_test_sweep(c.model, &p);
  for (unsigned i = 0; i < r->n; ++i) {
    assert_true(r->up[i].dynamic_factor > 0.5 && r->up[i].dynamic_factor < 20.0);
    assert_true(r->up[i].dte_pp < 1e-3);
  }
  gd_sweep_result_destroy(&r);
  gd_test_case_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_low_speed_limit),
      cmocka_unit_test(test_resonance_hysteresis),
      cmocka_unit_test(test_full_sweep_rectangular),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

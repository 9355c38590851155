/* The gear model through both integrators: the Table-1 pair of Temis et al. (2015) swept up
 * and down over 100…9000 rpm (12 speeds, settle 50 + record 10 mesh cycles per point) with
 * solver.method dopri5 and dop853 at the default tolerances (rtol 1e-8, atol 1e-12). Two
 * independent integrations of the same ODE must give the same answer (the model, events
 * and recorder are shared, so this checks the stepper and its dense output in the model's
 * non-smooth setting: contact loss and back-flank events, stiffness breakpoints):
 *   - K_v within 1e-4 relative at every point. Measured: 1.3e-5 at most (at 100 rpm, where
 *     the force maximum lies between samples and the two step sequences place their step
 *     ends, which the recorder also observes, differently); elsewhere ≤ 1.3e-7;
 *   - contact-loss fractions within 1e-5 (measured 1.1e-6: exact time shares between event
 *     times located to the solution's accuracy);
 *   - dop853 takes fewer steps than a third of dopri5's (measured 58 860 against 327 042).
 * Settle cycles: with only 20 (e.g. a 10-point sweep of bench/case.yaml) the down sweep
 * just after the jump (2078 rpm there) is still on its transient and lands on one of two
 * nearby responses (K_v 4.0745 or 4.0802) depending on rounding, for either method and at
 * any tolerance; 50 settle the whole grid here. Run time ~0.1 s.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "test_support.h"

/* Agreement bounds, see above. */
#define KV_REL_TOL 1e-4
#define LOSS_ABS_TOL 1e-5
#define MIN_STEP_RATIO 3.0

static gd_sweep_result *run(gd_model *m, const char *method) {
  gd_sweep_params p = gd_sweep_params_default();
  p.from_speed = 100.0 * GD_TEST_RPM;
  p.to_speed = 9000.0 * GD_TEST_RPM;
  p.points = 12;
  p.up = 1;
  p.down = 1;
  p.steady.settle_cycles = 50;
  p.steady.record_cycles = 10;
  p.steady.ode.method = method;
  gd_sweep_result *r = NULL;
  gd_error err;
  const gd_status s = gd_sweep_run(m, &p, NULL, NULL, &r, &err);
  if (s != GD_OK) {
    fail_msg("sweep (%s): %s", method, err.message);
  }
  return r;
}

static void test_dop853_agrees_with_dopri5(void **state) {
  (void)state;
  gd_pair_params pp = gd_test_paper_pair();
  gd_stiffness_params sp = {.model = "iso6336", .ramp = GD_TEST_RAMP};
  gd_model_params mp = gd_test_model_params();
  gd_test_case c;
  gd_test_case_make(&c, &pp, &sp, &mp);
  gd_sweep_result *a = run(c.model, "dopri5");
  gd_sweep_result *b = run(c.model, "dop853");
  assert_int_equal(a->n, b->n);
  double worst_kv = 0.0, worst_loss = 0.0;
  for (int dir = 0; dir < 2; ++dir) {
    const gd_point *pa = dir == 0 ? a->up : a->down, *pb = dir == 0 ? b->up : b->down;
    for (unsigned i = 0; i < a->n; ++i) {
      const double rel =
          fabs(pb[i].dynamic_factor - pa[i].dynamic_factor) / pa[i].dynamic_factor;
      const double dl = fabs(pb[i].contact_loss_fraction - pa[i].contact_loss_fraction);
      print_message("%-4s %7.1f rpm  K_v %.9f  %.9f  rel %.2e  loss %.6f %.6f\n",
                    dir == 0 ? "up" : "down", pa[i].pinion_speed / GD_TEST_RPM,
                    pa[i].dynamic_factor, pb[i].dynamic_factor, rel,
                    pa[i].contact_loss_fraction, pb[i].contact_loss_fraction);
      worst_kv = fmax(worst_kv, rel);
      worst_loss = fmax(worst_loss, dl);
    }
  }
  print_message("max rel K_v difference %.2e, max contact-loss difference %.2e; steps "
                "dopri5 %lu, dop853 %lu; rhs evaluations %lu, %lu\n",
                worst_kv, worst_loss, a->steps, b->steps, a->rhs_evals, b->rhs_evals);
  assert_true(worst_kv <= KV_REL_TOL);
  assert_true(worst_loss <= LOSS_ABS_TOL);
  assert_true(MIN_STEP_RATIO * (double)b->steps < (double)a->steps);
  gd_sweep_result_destroy(&a);
  gd_sweep_result_destroy(&b);
  gd_test_case_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dop853_agrees_with_dopri5),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The paper's study in kind (Temis, Kozharinov & Kalinin 2015, Figs. 2, 4, 5), with the
 * tooth-mechanics stiffness (`potential_energy`, the counterpart of the paper's FE curves):
 * 1. mesh-stiffness variation lower for HCR than for the standard pair (paper: 15–20 % vs
 *    7–8 %; here (max − min)/mean at 500 N·m);
 * 2. a resonance near 0.5 × the main resonance and one near the main resonance in the up
 *    sweep of both pairs (paper Fig. 4: peaks at 0.5, 1, 1.5, 2 ×);
 * 3. jumps and hysteresis for the standard pair around the main resonance (Fig. 4), none or
 *    a narrower band for HCR (Fig. 5: "a narrow band of resonant oscillations");
 * 4. HCR dynamic loads lower by roughly 30 % (Fig. 5): max K_v of HCR below 0.85 × standard.
 * Tolerances are those of "in kind": the paper gives no numbers to compare to a digit.
 * A coarse sweep (60 points, 0.2…1.3 × main resonance, 120 + 40 cycles) keeps it quick.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "test_support.h"

typedef struct {
  double variation, kv_max_up, band, main_rpm;
  int peak_half, peak_main, jumps;
} study;

static study run(const gd_pair_params *pp) {
  study out = {0};
  gd_stiffness_params sp = {.model = "potential_energy", .torque = 500.0};
  gd_model_params mp = gd_test_model_params();
  gd_test_case c;
  gd_test_case_make(&c, pp, &sp, &mp);
  double kmin, kmax;
  gd_stiffness_range(c.stiffness, &kmin, &kmax);
  out.variation = (kmax - kmin) / gd_stiffness_mean(c.stiffness);
  const double w0 = gd_model_main_resonance_speed(c.model);
  out.main_rpm = w0 / GD_TEST_RPM;
  gd_sweep_params p = gd_sweep_params_default();
  p.from_speed = 0.2 * w0;
  p.to_speed = 1.3 * w0;
  p.points = 60;
  p.steady.settle_cycles = 120;
  p.steady.record_cycles = 40;
  gd_sweep_result *r = gd_test_sweep(c.model, &p);
  for (unsigned i = 0; i < r->n; ++i) {
    out.kv_max_up = fmax(out.kv_max_up, r->up[i].dynamic_factor);
  }
  for (size_t i = 0; i < r->n_peaks; ++i) {
    if (r->peaks[i].direction != GD_SWEEP_UP) {
      continue;
    }
    if (fabs(r->peaks[i].ratio - 0.5) < 0.08) {
      out.peak_half = 1;
    }
    if (fabs(r->peaks[i].ratio - 1.0) < 0.15) {
      out.peak_main = 1;
    }
  }
  out.jumps = (int)r->n_jumps;
  out.band = (r->hysteresis_to - r->hysteresis_from) / w0;
  print_message("eps %.3f: variation %.3f, main resonance %.0f rpm, max Kv up %.3f, "
                "peaks 0.5x %d 1x %d, jumps %d, hysteresis band %.3f x main\n",
                gd_pair_get_geom(c.pair)->contact_ratio, out.variation, out.main_rpm,
                out.kv_max_up, out.peak_half, out.peak_main, out.jumps, out.band);
  gd_sweep_result_destroy(&r);
  gd_test_case_free(&c);
  return out;
}

static void test_paper_study_in_kind(void **state) {
  (void)state;
  const gd_pair_params std_pp = gd_test_paper_pair();
  const gd_pair_params hcr_pp = gd_test_hcr_pair();
  const study s = run(&std_pp);
  const study h = run(&hcr_pp);
  assert_true(h.variation < 0.7 * s.variation);     /* 1 */
  assert_true(s.peak_half && h.peak_half);           /* 2 */
  assert_true(s.peak_main && h.peak_main);
  assert_true(s.jumps >= 1 && s.band > 0.0);         /* 3 */
  assert_true(h.band < s.band);
  assert_true(h.kv_max_up < 0.85 * s.kv_max_up);     /* 4 */
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_paper_study_in_kind)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}

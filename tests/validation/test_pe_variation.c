/* Validation: variation of the potential-energy mesh stiffness over the mesh cycle for the
 * paper's Table-1 pair (ε_α = 1.755) and its HCR variant (ε_α = 2.081) at 500 N·m.
 *
 * Paper (Temis, Kozharinov & Kalinin 2015, Fig. 2 and text): "the variable component of
 * mesh stiffness for gear with ε < 2 is 15–20 %, for gear with HCR is 7–8 %" (Ansys FE,
 * 10 rpm; torque not stated). Their measure is not defined; half the peak-to-peak range over
 * the mean, (k_max − k_min)/(2 k_mean), is the reading that matches (docs/stiffness.md,
 * "Mesh stiffness variation"). Values obtained here (256 phases, Palmgren contact):
 *   standard: (max − min)/mean = 0.3213, first harmonic/mean = 0.1444, half p-p = 0.161;
 *   HCR:      (max − min)/mean = 0.1773, first harmonic/mean = 0.0103, half p-p = 0.0887.
 * Checks: the paper's qualitative result (HCR varies about half as much: ratio of the
 * peak-to-peak measures 0.4…0.7), the half-p-p values inside the paper's bands widened by
 * ±2 points (15–20 % → 13–22 %, 7–8 % → 5–10 %) since the measure is our reading, and the
 * obtained numbers as a regression to 1e-3 absolute.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "geardyn/gd_stiffness.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

typedef struct {
  double pp, h1, half_pp;
} variation;

static variation measure(gd_pair_params pp, double torque) {
  gd_pair *pair = NULL;
  gd_error err = {0};
  assert_int_equal(gd_pair_create(&pp, &pair, &err), GD_OK);
  gd_stiffness_params sp = {.model = "potential_energy", .torque = torque};
  gd_stiffness *s = NULL;
  assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_OK);
  double kmin, kmax;
  gd_stiffness_range(s, &kmin, &kmax);
  const double mean = gd_stiffness_mean(s);
  /* first Fourier coefficient by the rectangle rule on 4096 points (spectrally accurate for
   * the periodic piecewise-smooth k up to the jumps: error ~1/4096²) */
  enum { N = 4096 };
  double a = 0.0, b = 0.0;
  for (int i = 0; i < N; ++i) {
    const double p = (i + 0.5) / N, k = gd_stiffness_eval(s, p);
    a += k * cos(2.0 * PI * p);
    b += k * sin(2.0 * PI * p);
  }
  variation v = {(kmax - kmin) / mean, 2.0 * hypot(a, b) / N / mean, 0.5 * (kmax - kmin) / mean};
  print_message("torque %.0f N m: mean %.4g N/um, (max-min)/mean %.4f, h1/mean %.4f\n", torque,
                mean * 1e-6, v.pp, v.h1);
  gd_stiffness_destroy(&s);
  gd_pair_destroy(&pair);
  return v;
}

static void test_variation(void **state) {
  (void)state;
  const variation std = measure(gd_test_paper_pair(), 500.0);
  const variation hcr = measure(gd_test_hcr_pair(), 500.0);
  const double ratio = hcr.pp / std.pp;
  assert_true(ratio > 0.4 && ratio < 0.7);
  assert_true(std.half_pp > 0.13 && std.half_pp < 0.22);
  assert_true(hcr.half_pp > 0.05 && hcr.half_pp < 0.10);
  assert_true(fabs(std.pp - 0.3213) < 1e-3 && fabs(std.h1 - 0.1444) < 1e-3);
  assert_true(fabs(hcr.pp - 0.1773) < 1e-3 && fabs(hcr.h1 - 0.0103) < 1e-3);
  /* over the paper's torque range the picture stays (values printed for docs/stiffness.md) */
  const double torques[] = {100.0, 2000.0};
  for (int i = 0; i < 2; ++i) {
    const variation a = measure(gd_test_paper_pair(), torques[i]);
    const variation b = measure(gd_test_hcr_pair(), torques[i]);
    assert_true(b.pp < 0.7 * a.pp);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_variation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

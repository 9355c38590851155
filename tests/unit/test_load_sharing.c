/* Unit tests of the load sharing between tooth pairs (src/stiffness/load_sharing.c) and a
 * plausibility check of the resulting stiffness against ISO 6336-1.
 *
 * References:
 * - Equilibrium: Σ F_j = F (to 1e-12 relative); one pair in contact carries all of it.
 * - Symmetry: for z1 = z2 and equal racks the path of contact is symmetric about the pitch
 *   point; the two pairs at l1 = l_mid ± p_b/2 are mirror images (pinion root ↔ gear tip),
 *   so they share equally (phase p = ε_α/2 − 1/2).
 * - Compatibility with a separation e_j: a pair with e_j >= approach carries nothing.
 * - Tangent stiffness = dF/d(approach) by central differences; secant = F/approach; with
 *   the linear Hertz law both agree, with Palmgren (softening, δ_H ∝ Q^0.9) tangent > secant.
 * - Plausibility band against ISO 6336-1:2006 method B (clause 9; solid gears, no body
 *   torsion in its measurements, so our body term is excluded here): single-pair stiffness
 *   at the pitch point vs c′ b, within 20 %, and mean mesh stiffness vs c_γα b within 25 %,
 *   for the Table-1 pair at 500 N·m. ISO's c′ = 0.8 c′_th C_B is an empirical value (C_M
 *   = 0.8 brings theory to measurements), hence a band, not a tolerance. Values obtained
 *   (Palmgren): single pair 0.833 c′ b, mean 0.835 c_γα b; linear Hertz 1.127 and 1.119.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "geardyn/gd_stiffness.h"
#include "geardyn/gd_tooth.h"
#include "test_support.h"

static void assert_rel(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want))) {
    fail_msg("got %.12g, want %.12g (relative tolerance %.1e)", got, want, rel);
  }
}

typedef struct {
  gd_pair *pair;
  gd_mesh *mesh;
  double force; /* 500 N·m on the pinion */
} fixture;

static fixture make(gd_pair_params pp, gd_hertz_law law) {
  fixture fx = {0};
  gd_error err = {0};
  assert_int_equal(gd_pair_create(&pp, &fx.pair, &err), GD_OK);
  gd_mesh_options opt = {law, 0};
  if (gd_mesh_create(fx.pair, &opt, &fx.mesh, &err) != GD_OK) {
    fail_msg("%s", err.message);
  }
  fx.force = 500.0 / gd_pair_get_geom(fx.pair)->gear[GD_PINION].base_radius;
  return fx;
}

static void release(fixture *fx) {
  gd_mesh_destroy(&fx->mesh);
  assert_null(fx->mesh);
  gd_mesh_destroy(&fx->mesh);
  gd_pair_destroy(&fx->pair);
}

static void test_equilibrium_and_parts(void **state) {
  (void)state;
  gd_pair_params pp[2] = {gd_test_paper_pair(), gd_test_hcr_pair()};
  for (int c = 0; c < 2; ++c) {
    fixture fx = make(pp[c], GD_HERTZ_PALMGREN);
    const double eps = gd_pair_get_geom(fx.pair)->contact_ratio;
    for (int i = 0; i < 64; ++i) {
      const double p = (i + 0.5) / 64.0;
      gd_mesh_state s;
      gd_error err = {0};
      assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force, NULL, &s, &err), GD_OK);
      /* pairs in contact: those with p + j < ε */
      assert_int_equal(s.n_pairs, (int)ceil(eps - p));
      double sum = 0.0, share = 0.0, parts = 0.0;
      for (int j = 0; j < s.n_pairs; ++j) {
        sum += s.load[j];
        share += s.share[j];
        assert_true(s.load[j] > 0.0);
      }
      assert_rel(sum, fx.force, 1e-12);
      assert_rel(share, 1.0, 1e-12);
      for (int g = 0; g < 2; ++g) {
        parts += s.bending[g] + s.foundation[g] + s.contact[g] + s.body[g];
      }
      assert_rel(parts, s.approach, 1e-10);
      assert_rel(s.k_secant, fx.force / s.approach, 1e-14);
      if (s.n_pairs == 1) {
        assert_rel(s.share[0], 1.0, 1e-12);
      }
    }
    release(&fx);
  }
}

static void test_symmetric_pairs(void **state) {
  (void)state;
  gd_pair_params pp = gd_test_paper_pair();
  pp.gear[GD_PINION].teeth = 50;
  pp.gear[GD_GEAR].teeth = 50;
  fixture fx = make(pp, GD_HERTZ_PALMGREN);
  const double eps = gd_pair_get_geom(fx.pair)->contact_ratio;
  gd_mesh_state s;
  gd_error err = {0};
  assert_int_equal(gd_mesh_solve(fx.mesh, 0.5 * eps - 0.5, fx.force, NULL, &s, &err), GD_OK);
  assert_int_equal(s.n_pairs, 2);
  assert_rel(s.share[0], 0.5, 1e-9);
  assert_rel(s.share[1], 0.5, 1e-9);
  /* mirror images: pinion radius of one pair = gear radius of the other */
  assert_rel(s.radius[GD_PINION][0], s.radius[GD_GEAR][1], 1e-12);
  release(&fx);
}

static void test_separation(void **state) {
  (void)state;
  fixture fx = make(gd_test_paper_pair(), GD_HERTZ_PALMGREN);
  gd_error err = {0};
  gd_mesh_state s0, s1, s2;
  const double p = 0.375;
  assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force, NULL, &s0, &err), GD_OK);
  assert_int_equal(s0.n_pairs, 2);
  /* a separation larger than the approach: pair 1 unloaded, pair 0 alone = its single-pair
   * state; the approach grows by nothing else */
  double e_big[2] = {0.0, 1e-3};
  assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force, e_big, &s1, &err), GD_OK);
  assert_true(s1.load[1] == 0.0);
  assert_rel(s1.load[0], fx.force, 1e-12);
  /* a small separation (2 µm) of pair 1 shifts load to pair 0 */
  double e_small[2] = {0.0, 2e-6};
  assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force, e_small, &s2, &err), GD_OK);
  assert_true(s2.share[0] > s0.share[0] && s2.share[1] > 0.0);
  assert_true(s2.approach > s0.approach && s2.approach < s1.approach);
  /* bad input */
  assert_int_equal(gd_mesh_solve(fx.mesh, p, -1.0, NULL, &s2, &err), GD_EINVAL);
  release(&fx);
}

static void test_tangent_secant(void **state) {
  (void)state;
  for (int law = 0; law < 2; ++law) {
    fixture fx = make(gd_test_paper_pair(), law == 0 ? GD_HERTZ_PALMGREN : GD_HERTZ_LINEAR);
    gd_error err = {0};
    for (int i = 0; i < 8; ++i) {
      const double p = (i + 0.25) / 8.0, h = 1e-4 * fx.force;
      gd_mesh_state s, sp, sm;
      assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force, NULL, &s, &err), GD_OK);
      assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force + h, NULL, &sp, &err), GD_OK);
      assert_int_equal(gd_mesh_solve(fx.mesh, p, fx.force - h, NULL, &sm, &err), GD_OK);
      assert_rel(s.k_tangent, 2.0 * h / (sp.approach - sm.approach), 1e-6);
      if (law == 0) {
        assert_true(s.k_tangent > s.k_secant);
      } else {
        assert_rel(s.k_tangent, s.k_secant, 1e-10);
      }
    }
    release(&fx);
  }
}

/* Stiffness without the body torsion (ISO's measurements are of solid gears near the teeth). */
static double k_no_body(const gd_mesh_state *s, double force) {
  return force / (s->approach - s->body[0] - s->body[1]);
}

static void test_iso_plausibility(void **state) {
  (void)state;
  for (int law = 0; law < 2; ++law) {
    fixture fx = make(gd_test_paper_pair(), law == 0 ? GD_HERTZ_PALMGREN : GD_HERTZ_LINEAR);
    gd_error err = {0};
    gd_iso6336 iso;
    assert_int_equal(gd_iso6336_compute(fx.pair, &iso, &err), GD_OK);
    const gd_pair_geom *g = gd_pair_get_geom(fx.pair);
    const double b = gd_pair_get_params(fx.pair)->face_width;
    /* pitch point: l1 = r_b1 tan α_w, phase (l1 − l_SAP1)/p_b */
    const double t1t2 = g->center_distance * sin(g->operating_pressure_angle);
    const double rb2 = g->gear[GD_GEAR].base_radius, ra2 = g->gear[GD_GEAR].tip_radius;
    const double l_sap1 = t1t2 - sqrt(ra2 * ra2 - rb2 * rb2);
    const double l_pitch = g->gear[GD_PINION].base_radius * tan(g->operating_pressure_angle);
    const double p_pitch = (l_pitch - l_sap1) / g->base_pitch;
    gd_mesh_state s;
    assert_int_equal(gd_mesh_solve(fx.mesh, p_pitch, fx.force, NULL, &s, &err), GD_OK);
    assert_int_equal(s.n_pairs, 1);
    const double single = k_no_body(&s, fx.force) / (iso.c_single * b);
    double mean = 0.0;
    enum { N = 256 };
    for (int i = 0; i < N; ++i) {
      assert_int_equal(gd_mesh_solve(fx.mesh, (double)i / N, fx.force, NULL, &s, &err), GD_OK);
      mean += k_no_body(&s, fx.force) / N;
    }
    mean /= iso.c_gamma_alpha * b;
    print_message("%s: single pair at the pitch point / (c' b) = %.4f, mean / (c_ga b) = %.4f\n",
                  law == 0 ? "Palmgren" : "linear Hertz", single, mean);
    assert_true(fabs(single - 1.0) <= 0.20);
    assert_true(fabs(mean - 1.0) <= 0.25);
    release(&fx);
  }
}

static void test_mesh_errors(void **state) {
  (void)state;
  gd_error err = {0};
  gd_mesh *m = NULL;
  assert_int_equal(gd_mesh_create(NULL, NULL, &m, &err), GD_EINVAL);
  assert_null(m);
  /* defaults (NULL options) work and give the Palmgren law */
  gd_pair_params pp = gd_test_paper_pair();
  gd_pair *pair = NULL;
  assert_int_equal(gd_pair_create(&pp, &pair, &err), GD_OK);
  assert_int_equal(gd_mesh_create(pair, NULL, &m, &err), GD_OK);
  assert_non_null(gd_mesh_get_form(m, GD_GEAR));
  assert_null(gd_mesh_get_form(m, 3));
  gd_mesh_destroy(&m);
  gd_pair_destroy(&pair);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_equilibrium_and_parts),
      cmocka_unit_test(test_symmetric_pairs),
      cmocka_unit_test(test_separation),
      cmocka_unit_test(test_tangent_secant),
      cmocka_unit_test(test_iso_plausibility),
      cmocka_unit_test(test_mesh_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

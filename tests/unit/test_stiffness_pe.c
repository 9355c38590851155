/* Unit tests of the mesh stiffness model "potential_energy" and of the kz(t, M) tables
 * (src/stiffness/model_potential_energy.c).
 *
 * References: the model is a periodic table of the load-sharing solution, so at its table
 * phases it must equal gd_mesh_solve's secant stiffness (independent path through the
 * public API, 1e-12); between them cubic Hermite interpolation of a smooth curve (1e-8 at
 * 256 points, GD_PE_MID_TOL); the pair count follows ε_α = n0 + f
 * (n0 + 1 on [0, f), n0 on [f, 1)); the jump sits within GD_PE_JUMP_WIDTH (2.5e-10) of f.
 * Tables over torque: exact at the grid torques, linear between, clamped outside.
 * Secant stiffness F/δ rises with load because Palmgren's δ_H ∝ F^0.9 softens less than
 * linearly (all other terms are linear).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "geardyn/gd_config.h"
#include "geardyn/gd_stiffness.h"
#include "geardyn/gd_tooth.h"
#include "test_support.h"

static void assert_rel(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want))) {
    fail_msg("got %.12g, want %.12g (relative tolerance %.1e)", got, want, rel);
  }
}

static gd_stiffness *make_model(const gd_pair *pair, double torque) {
  gd_stiffness_params sp = {.model = "potential_energy", .torque = torque};
  gd_stiffness *s = NULL;
  gd_error err = {0};
  if (gd_stiffness_create(pair, &sp, &s, &err) != GD_OK) {
    fail_msg("%s", err.message);
  }
  return s;
}

/* Midway between the 256 table points the C1 cubic Hermite interpolant (Bessel tangents,
 * O(h³)) of the smooth k(p) is within this of the load sharing itself (measured 9.8e-10
 * Table 1, 4.5e-10 HCR; the piecewise-linear table it replaced was within 1e-5). */
#define GD_PE_MID_TOL 1e-8

static void test_model_matches_load_sharing(void **state) {
  (void)state;
  gd_pair_params pp[2] = {gd_test_paper_pair(), gd_test_hcr_pair()};
  for (int c = 0; c < 2; ++c) {
    gd_pair *pair = NULL;
    gd_error err = {0};
    assert_int_equal(gd_pair_create(&pp[c], &pair, &err), GD_OK);
    gd_stiffness *s = make_model(pair, 500.0);
    assert_string_equal(gd_stiffness_model_name(s), "potential_energy");
    gd_mesh *m = NULL;
    assert_int_equal(gd_mesh_create(pair, NULL, &m, &err), GD_OK);
    const gd_pair_geom *g = gd_pair_get_geom(pair);
    const double force = 500.0 / g->gear[GD_PINION].base_radius;
    const double eps = g->contact_ratio, f = eps - floor(eps);
    double worst_mid = 0.0;
    for (int i = 0; i < 256; ++i) {
      gd_mesh_state ms;
      const double p = i / 256.0;
      if (fabs(p - f) < 1e-6) {
        continue;
      }
      assert_int_equal(gd_mesh_solve(m, p, force, NULL, &ms, &err), GD_OK);
      assert_rel(gd_stiffness_eval(s, p), ms.k_secant, 1e-12);
      assert_int_equal(gd_stiffness_pairs_in_contact(s, p), ms.n_pairs);
      /* midway between table points: cubic Hermite interpolation of a smooth curve */
      const double q = (i + 0.5) / 256.0;
      if (fabs(q - f) > 1.0 / 256.0 && q < 1.0 - 1.0 / 512.0) {
        assert_int_equal(gd_mesh_solve(m, q, force, NULL, &ms, &err), GD_OK);
        assert_rel(gd_stiffness_eval(s, q), ms.k_secant, GD_PE_MID_TOL);
        worst_mid = fmax(worst_mid, fabs(gd_stiffness_eval(s, q) / ms.k_secant - 1.0));
      }
    }
    print_message("%s: max relative error midway between the table points %.2e\n",
                  c == 0 ? "Table 1" : "HCR", worst_mid);
    /* the jump at f: both sides */
    gd_mesh_state before, after;
    assert_int_equal(gd_mesh_solve(m, f - 1e-7, force, NULL, &before, &err), GD_OK);
    assert_int_equal(gd_mesh_solve(m, f + 1e-7, force, NULL, &after, &err), GD_OK);
    assert_int_equal(before.n_pairs, after.n_pairs + 1);
    assert_rel(gd_stiffness_eval(s, f - 2e-9), before.k_secant, 1e-5);
    assert_rel(gd_stiffness_eval(s, f + 1e-9), after.k_secant, 1e-5);
    /* the jumps alone are breakpoints (their 2.5e-10-wide ramps lie inside the 1e-9 the
     * dynamic model keeps from a breakpoint) */
    const double *bp = NULL;
    assert_int_equal(gd_stiffness_breakpoints(s, &bp), 2);
    assert_true(bp[0] == 0.0);
    assert_rel(bp[1], f, 1e-15);
    assert_rel(gd_stiffness_eval(s, 1.0 - 1e-9), gd_stiffness_eval(s, 1.0 - 2e-9), 1e-6);
    double kmin, kmax;
    gd_stiffness_range(s, &kmin, &kmax);
    assert_true(kmin < gd_stiffness_mean(s) && gd_stiffness_mean(s) < kmax);
    gd_mesh_destroy(&m);
    gd_stiffness_destroy(&s);
    gd_pair_destroy(&pair);
  }
}

static void test_model_errors(void **state) {
  (void)state;
  gd_pair *pair = gd_test_pair_new(gd_test_paper_pair());
  gd_error err = {0};
  gd_stiffness_params sp = {.model = "potential_energy"}; /* torque 0 */
  gd_stiffness *s = NULL;
  assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_EINPUT);
  assert_non_null(strstr(err.message, "load.torque_Nm"));
  assert_null(s);
  sp.torque = 500.0;
  assert_int_equal(gd_stiffness_create(NULL, &sp, &s, &err), GD_EINVAL);
  gd_pair_destroy(&pair);
}

static void test_kz_tables(void **state) {
  (void)state;
  gd_pair *pair = gd_test_pair_new(gd_test_paper_pair());
  gd_error err = {0};
  const double torques[] = {100.0, 500.0, 1000.0, 2000.0};
  gd_kz_tables *t = NULL;
  assert_int_equal(gd_kz_tables_create(pair, torques, 4, 128, &t, &err), GD_OK);
  gd_stiffness *s100 = make_model(pair, 100.0), *s500 = make_model(pair, 500.0);
  gd_stiffness *s2000 = make_model(pair, 2000.0);
  for (int i = 0; i < 128; ++i) {
    const double p = (i + 0.5) / 128.0;
    /* grid torque: the table equals a single-torque model (128 vs 256 phases: 1e-4) */
    assert_rel(gd_kz_tables_eval(t, p, 500.0), gd_stiffness_eval(s500, p), 1e-4);
    /* clamped outside */
    assert_rel(gd_kz_tables_eval(t, p, 50.0), gd_kz_tables_eval(t, p, 100.0), 1e-15);
    assert_rel(gd_kz_tables_eval(t, p, 3000.0), gd_kz_tables_eval(t, p, 2000.0), 1e-15);
    /* linear between grid torques */
    const double k1 = gd_kz_tables_eval(t, p, 100.0), k2 = gd_kz_tables_eval(t, p, 500.0);
    assert_rel(gd_kz_tables_eval(t, p, 200.0), 0.75 * k1 + 0.25 * k2, 1e-12);
    /* load dependence: secant stiffness rises with torque */
    assert_true(gd_stiffness_eval(s100, p) < gd_stiffness_eval(s500, p));
    assert_true(gd_stiffness_eval(s500, p) < gd_stiffness_eval(s2000, p));
  }
  const double bad[] = {500.0, 100.0};
  gd_kz_tables *t2 = NULL;
  assert_int_equal(gd_kz_tables_create(pair, bad, 2, 0, &t2, &err), GD_EINPUT);
  assert_null(t2);
  gd_stiffness_destroy(&s100);
  gd_stiffness_destroy(&s500);
  gd_stiffness_destroy(&s2000);
  gd_kz_tables_destroy(&t);
  assert_null(t);
  gd_kz_tables_destroy(&t);
  gd_pair_destroy(&pair);
}

/* Tables over several torques share the tooth compliances (load independent) between the
 * torques and compute the load sharing per torque (model_potential_energy.c,
 * pe_build_many): at every grid torque they must be the single-torque model bit for bit,
 * with and without tip relief (the separations enter the load sharing only). */
static void test_kz_tables_exact(void **state) {
  (void)state;
  gd_pair *pair = gd_test_pair_new(gd_test_hcr_pair());
  gd_error err = {0};
  const double torques[] = {100.0, 500.0, 2000.0};
  gd_mesh_mods mods;
  memset(&mods, 0, sizeof mods);
  mods.gear[GD_PINION].tip_relief = 10e-6;
  mods.gear[GD_GEAR].tip_relief = 8e-6;
  for (int relief = 0; relief < 2; ++relief) {
    const gd_mesh_mods *mp = relief ? &mods : NULL;
    gd_kz_tables *t = NULL;
    assert_int_equal(gd_kz_tables_create_mods(pair, mp, torques, 3, 0, &t, &err), GD_OK);
    for (int i = 0; i < 3; ++i) {
      gd_stiffness_params sp = {.model = "potential_energy", .torque = torques[i], .mods = mp};
      gd_stiffness *s = NULL;
      assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_OK);
      for (int k = 0; k < 512; ++k) {
        const double p = (k + 0.25) / 512.0;
        const double a = gd_kz_tables_eval(t, p, torques[i]), b = gd_stiffness_eval(s, p);
        if (a != b) {
          fail_msg("relief %d, torque %g, phase %g: table %.17g, model %.17g", relief,
                   torques[i], p, a, b);
        }
      }
      gd_stiffness_destroy(&s);
    }
    gd_kz_tables_destroy(&t);
  }
  gd_pair_destroy(&pair);
}

/* The input file selects the model and gives its torque (load.torque_Nm, N·m). */
static void test_from_config(void **state) {
  (void)state;
  gd_config cfg;
  gd_error err = {0};
  const char *yaml = "load: {torque_Nm: 750.0}\nmesh_stiffness: {model: potential_energy}\n";
  if (gd_config_load_string(yaml, "pair.yaml", NULL, NULL, 0, &cfg, &err) != GD_OK) {
    fail_msg("%s", err.message);
  }
  const gd_stiffness_params sp = gd_config_stiffness_params(&cfg);
  assert_string_equal(sp.model, "potential_energy");
  assert_true(sp.torque == 750.0);
  gd_pair *pair = NULL;
  assert_int_equal(gd_pair_create(&cfg.pair, &pair, &err), GD_OK);
  gd_stiffness *s = NULL;
  assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_OK);
  gd_stiffness *ref = make_model(pair, 750.0);
  assert_rel(gd_stiffness_mean(s), gd_stiffness_mean(ref), 1e-15);
  gd_stiffness_destroy(&s);
  gd_stiffness_destroy(&ref);
  gd_pair_destroy(&pair);
  gd_config_free(&cfg);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_model_matches_load_sharing),
      cmocka_unit_test(test_model_errors),
      cmocka_unit_test(test_kz_tables),
      cmocka_unit_test(test_kz_tables_exact),
      cmocka_unit_test(test_from_config),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

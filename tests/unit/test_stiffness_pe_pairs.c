/* Unit tests of the per-pair stiffness of the "potential_energy" model (pair_stiffness in
 * src/stiffness/model_potential_energy.c): κ_j = F_j / (approach − e_j), the secant of pair
 * j at the configured load.
 *
 * References (independent computations through the public load-sharing API):
 * - Σ_j κ(p + j) equals the model's k(p) = F / approach at every phase (perfect gears: the
 *   pairs share one approach), within 1e-9 relative (both sides interpolate the same nodes
 *   linearly; only rounding differs);
 * - at the table phases the shares κ_j / Σ κ equal gd_mesh_solve's F_j / F (1e-12);
 * - κ = 0 outside [0, ε_α);
 * - the per-pair dynamic model (contact.model per_pair) uses these κ_j: at the static state
 *   its working pairs carry F_j = κ_j x, and their stiffnesses add up to k(p) (1e-9).
 * - with tip relief, at the static deflection the per-pair model's pairs carry the load
 *   sharing's loads (gd_mesh_solve with the same reliefs), on the working flank and, at the
 *   mirrored phase, on the back flank (1e-9).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "geardyn/gd_dynamics.h"
#include "geardyn/gd_stiffness.h"
#include "geardyn/gd_tooth.h"
#include "stiffness/stiffness_impl.h" /* gd_stiffness_pair_stiffness */
#include "test_support.h"

static void assert_rel(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want))) {
    fail_msg("got %.12g, want %.12g (relative tolerance %.1e)", got, want, rel);
  }
}

/* Phases of the model's table: GD_PE_PHASES = 256 uniform points (model_potential_energy.c). */
#define PE_TABLE_PHASES 256
/* Off-node test phases per cycle (an irrational step, so no node is hit exactly). */
#define N_TEST_PHASES 997

static void test_sum_and_shares(void **state) {
  (void)state;
  gd_pair_params pp[2] = {gd_test_paper_pair(), gd_test_hcr_pair()};
  for (int c = 0; c < 2; ++c) {
    gd_pair *pair = NULL;
    gd_error err = {0};
    assert_int_equal(gd_pair_create(&pp[c], &pair, &err), GD_OK);
    gd_stiffness_params sp = {.model = "potential_energy", .torque = 500.0};
    gd_stiffness *s = NULL;
    assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_OK);
    const gd_pair_geom *g = gd_pair_get_geom(pair);
    const double eps = g->contact_ratio, f = eps - floor(eps);
    const double force = 500.0 / g->gear[GD_PINION].base_radius;
    for (int i = 0; i < N_TEST_PHASES; ++i) {
      const double p = fmod(0.5 + (double)i * 0.6180339887498949, 1.0);
      double sum = 0.0;
      for (int j = 0; j < GD_MESH_MAX_PAIRS; ++j) {
        const double k = gd_stiffness_pair_stiffness(s, p + j);
        assert_true(k >= 0.0);
        assert_true((p + j < eps) == (k > 0.0));
        sum += k;
      }
      assert_rel(sum, gd_stiffness_eval(s, p), 1e-9);
    }
    assert_true(gd_stiffness_pair_stiffness(s, -1e-3) == 0.0);
    assert_true(gd_stiffness_pair_stiffness(s, eps) == 0.0);
    gd_mesh *m = NULL;
    assert_int_equal(gd_mesh_create(pair, NULL, &m, &err), GD_OK);
    for (int i = 0; i < PE_TABLE_PHASES; ++i) {
      const double p = (double)i / PE_TABLE_PHASES;
      if (fabs(p - f) < 1e-6) {
        continue;
      }
      gd_mesh_state ms;
      assert_int_equal(gd_mesh_solve(m, p, force, NULL, &ms, &err), GD_OK);
      double sum = 0.0;
      for (int j = 0; j < ms.n_pairs; ++j) {
        sum += gd_stiffness_pair_stiffness(s, p + j);
      }
      for (int j = 0; j < ms.n_pairs; ++j) {
        assert_rel(gd_stiffness_pair_stiffness(s, p + j) / sum, ms.share[j], 1e-12);
      }
    }
    gd_mesh_destroy(&m);
    gd_stiffness_destroy(&s);
    gd_pair_destroy(&pair);
  }
}

static void test_per_pair_model(void **state) {
  (void)state;
  gd_pair *pair = gd_test_pair_new(gd_test_paper_pair());
  gd_error err = {0};
  gd_stiffness_params sp = {.model = "potential_energy", .torque = 500.0};
  gd_stiffness *s = NULL;
  assert_int_equal(gd_stiffness_create(pair, &sp, &s, &err), GD_OK);
  gd_model_params mp = {.torque = 500.0, .contact_model = GD_CONTACT_MODEL_PER_PAIR};
  gd_model *m = NULL;
  assert_int_equal(gd_model_create(pair, s, &mp, &m, &err), GD_OK);
  for (int i = 0; i < 16; ++i) {
    const double p0 = 0.03 + (double)i / 16.0;
    assert_int_equal(gd_model_set_operating_point(m, 100.0, p0), GD_OK);
    double y[GD_MODEL_DIM];
    gd_model_static_state(m, y);
    gd_model_sync_contact(m, 0.0, y);
    gd_pair_obs po[16];
    const size_t n = gd_model_observe_pairs(m, 0.0, y, po, 16);
    double ksum = 0.0;
    for (size_t j = 0; j < n; ++j) {
      if (!po[j].back && po[j].stiffness > 0.0) {
        assert_rel(po[j].stiffness, gd_stiffness_pair_stiffness(s, po[j].age), 1e-14);
        ksum += po[j].stiffness;
      }
    }
    assert_rel(ksum, gd_stiffness_eval(s, p0), 1e-9);
  }
  gd_model_destroy(&m);
  gd_stiffness_destroy(&s);
  gd_pair_destroy(&pair);
}

/* Per-pair contact with tip relief (no load dependence): each pair's spring is compressed by
 * the mesh deflection minus its relief gap, so at the static deflection x = F / k(p) the
 * pairs carry the loads of the load sharing (gd_mesh_solve with the same reliefs) and add
 * up to F: at the table nodes to 1e-9 (κ_j and k are exact there), off the nodes to 1e-6 (the
 * separate interpolation of κ_j and k; measured 1.1e-9). Without the gaps (before
 * they entered the per-pair law) the relieved pairs were compressed by the full x, carried
 * more than their share and the test failed. */
#define RELIEF_UM 10.0

/* The Table-1 pair at 500 N·m with tip reliefs (µm) on pinion and gear: the potential_energy
 * stiffness, the per-pair model on it, and a mesh with the same reliefs (the reference load
 * sharing, gd_mesh_solve_at). */
typedef struct {
  gd_pair *pair;
  gd_mesh_mods mods;
  gd_stiffness *s;
  gd_model *m;
  gd_mesh *mesh;
} relief_case;

static void relief_case_make(relief_case *c, double pinion_um, double gear_um) {
  gd_error err = {0};
  c->pair = gd_test_pair_new(gd_test_paper_pair());
  memset(&c->mods, 0, sizeof c->mods);
  c->mods.gear[GD_PINION].tip_relief = pinion_um * 1e-6;
  c->mods.gear[GD_GEAR].tip_relief = gear_um * 1e-6;
  gd_stiffness_params sp = {.model = "potential_energy", .torque = 500.0, .mods = &c->mods};
  c->s = NULL;
  assert_int_equal(gd_stiffness_create(c->pair, &sp, &c->s, &err), GD_OK);
  gd_model_params mp = {.torque = 500.0, .contact_model = GD_CONTACT_MODEL_PER_PAIR};
  c->m = NULL;
  assert_int_equal(gd_model_create(c->pair, c->s, &mp, &c->m, &err), GD_OK);
  c->mesh = NULL;
  assert_int_equal(gd_mesh_create(c->pair, NULL, &c->mesh, &err), GD_OK);
  assert_int_equal(gd_mesh_set_mods(c->mesh, &c->mods, &err), GD_OK);
}

static void relief_case_free(relief_case *c) {
  gd_mesh_destroy(&c->mesh);
  gd_model_destroy(&c->m);
  gd_stiffness_destroy(&c->s);
  gd_pair_destroy(&c->pair);
}

static void test_relief_static_load(void **state) {
  (void)state;
  relief_case c;
  relief_case_make(&c, RELIEF_UM, RELIEF_UM);
  gd_pair *pair = c.pair;
  gd_stiffness *s = c.s;
  gd_model *m = c.m;
  gd_mesh *mesh = c.mesh;
  gd_error err = {0};
  const gd_pair_geom *g = gd_pair_get_geom(pair);
  const double rb1 = g->gear[GD_PINION].base_radius;
  const double force = 500.0 / rb1;
  const double f_eps = g->contact_ratio - floor(g->contact_ratio);
  double worst_node = 0.0, worst_off = 0.0;
  for (int i = 0; i < 2 * PE_TABLE_PHASES; ++i) {
    const int node = i % 2 == 0;
    const double p = node ? (double)(i / 2) / PE_TABLE_PHASES
                          : fmod(0.5 + (double)i * 0.6180339887498949, 1.0);
    if (fabs(p - f_eps) < 1e-6 || p < 1e-6) {
      continue; /* the jumps of k */
    }
    assert_int_equal(gd_model_set_operating_point(m, 100.0, p), GD_OK);
    double y[GD_MODEL_DIM] = {force / gd_stiffness_eval(s, p) / rb1, 0.0, 0.0, 0.0};
    gd_model_sync_contact(m, 0.0, y);
    gd_model_obs o;
    gd_model_observe(m, 0.0, y, &o);
    const double dev = fabs(o.force - force) / force;
    if (node) {
      worst_node = fmax(worst_node, dev);
      gd_mesh_state ms;
      assert_int_equal(gd_mesh_solve_at(mesh, 0, p, force, &ms, &err), GD_OK);
      gd_pair_obs po[16];
      const size_t n = gd_model_observe_pairs(m, 0.0, y, po, 16);
      for (size_t j = 0; j < n; ++j) {
        if (!po[j].back && po[j].slot < ms.n_pairs) {
          assert_true(fabs(po[j].force - ms.load[po[j].slot]) <= 1e-9 * force);
        }
      }
    } else {
      worst_off = fmax(worst_off, dev);
    }
  }
  print_message("relief %g um: static per-pair force vs F: %.2e at nodes, %.2e off nodes\n",
                RELIEF_UM, worst_node, worst_off);
  assert_true(worst_node <= 1e-9);
  assert_true(worst_off <= 1e-6);
  relief_case_free(&c);
}

/* The same on the back flank: a back pair of back age b sits where the working pair of age
 * ε − b would and opens by that pair's gap (both flanks relieved alike), so held at the
 * static back deflection d = F / k(p') of the mirrored working phase p' = frac(ε − δ − p)
 * (x = −j_n − d) the back pairs carry the load sharing's loads of phase p' (the pair of
 * back age b being its pair ε − b − p') and add up to −F. Independent of the slot mapping:
 * each back pair is matched by its own observed age. Fails if the back gap is left out,
 * has the wrong sign or is taken at b instead of ε − b (the reliefs differ: with equal
 * reliefs on both gears g(a) = g(ε − a)). */
#define GEAR_RELIEF_UM 4.0

static void test_relief_static_load_back(void **state) {
  (void)state;
  relief_case c;
  relief_case_make(&c, RELIEF_UM, GEAR_RELIEF_UM); /* unequal: g(a) != g(ε − a) */
  gd_pair *pair = c.pair;
  gd_stiffness *s = c.s;
  gd_model *m = c.m;
  gd_mesh *mesh = c.mesh;
  gd_error err = {0};
  const gd_pair_geom *g = gd_pair_get_geom(pair);
  const double rb1 = g->gear[GD_PINION].base_radius;
  const double jn = gd_pair_get_params(pair)->backlash;
  const double eps = g->contact_ratio;
  const double delta = gd_model_back_offset(m);
  const double force = 500.0 / rb1;
  const double f_eps = eps - floor(eps);
  int checked = 0, doubles = 0;
  for (int i = 0; i < PE_TABLE_PHASES; ++i) {
    const double pm = (double)i / PE_TABLE_PHASES; /* the mirrored phase p', a node */
    if (fabs(pm - f_eps) < 1e-6 || pm < 1e-6) {
      continue; /* the jumps of k */
    }
    double p = eps - delta - pm;
    p -= floor(p);
    if (p < 1e-6 || p > 1.0 - 1e-6) {
      continue;
    }
    assert_int_equal(gd_model_set_operating_point(m, 100.0, p), GD_OK);
    const double d = force / gd_stiffness_eval(s, pm);
    double y[GD_MODEL_DIM] = {(-jn - d) / rb1, 0.0, 0.0, 0.0};
    gd_model_sync_contact(m, 0.0, y);
    gd_model_obs o;
    gd_model_observe(m, 0.0, y, &o);
    assert_true(fabs(o.force + force) <= 1e-9 * force);
    gd_mesh_state ms;
    assert_int_equal(gd_mesh_solve_at(mesh, 0, pm, force, &ms, &err), GD_OK);
    gd_pair_obs po[16];
    const size_t n = gd_model_observe_pairs(m, 0.0, y, po, 16);
    int loaded = 0;
    for (size_t j = 0; j < n; ++j) {
      if (!po[j].back || !(po[j].force < 0.0)) {
        continue;
      }
      const double k_pair = eps - po[j].age - pm; /* its pair number at phase p' */
      const long kk = lround(k_pair);
      assert_true(fabs(k_pair - (double)kk) < 1e-9 && kk >= 0 && kk < ms.n_pairs);
      if (!(fabs(-po[j].force - ms.load[kk]) <= 1e-9 * force)) {
        fail_msg("phase %g: back pair of age %g carries %.9g N, the load sharing %.9g N", p,
                 po[j].age, -po[j].force, ms.load[kk]);
      }
      ++loaded;
    }
    doubles += loaded == 2;
    ++checked;
  }
  assert_true(checked > 200);
  assert_true(doubles > 10);
  relief_case_free(&c);
}

/* Load-share weights with tip relief (gd_stiffness_pair_weights, used by friction and the
 * root-stress tracker): the load sharing's own shares F_j / F (gd_mesh_solve_at with the
 * same reliefs) at the table nodes, 1e-11 (measured 8.8e-13); between the nodes within 1e-6
 * (interpolation; measured 1.2e-9).
 * The stiffness ratio κ_j / Σκ, right without relief, is off by several percentage points
 * here (a relieved pair is compressed by less than its mate); the test asserts that the two
 * differ by more than 1e-2 somewhere, so that it tests the relief case at all. */
static void test_relief_load_shares(void **state) {
  (void)state;
  relief_case c;
  relief_case_make(&c, RELIEF_UM, RELIEF_UM);
  gd_pair *pair = c.pair;
  gd_stiffness *s = c.s;
  gd_mesh *mesh = c.mesh;
  gd_error err = {0};
  const gd_pair_geom *g = gd_pair_get_geom(pair);
  const double eps = g->contact_ratio, f_eps = eps - floor(eps);
  const double force = 500.0 / g->gear[GD_PINION].base_radius;
  double kappa_off = 0.0, worst_node = 0.0, worst_off = 0.0;
  for (int i = 0; i < 2 * PE_TABLE_PHASES; ++i) {
    const int node = i % 2 == 0;
    const double p = node ? (double)(i / 2) / PE_TABLE_PHASES
                          : fmod(0.5 + (double)i * 0.6180339887498949, 1.0);
    if (fabs(p - f_eps) < 1e-6 || p < 1e-6) {
      continue; /* the jumps */
    }
    double w[GD_MESH_MAX_PAIRS], total = 0.0;
    const int n = gd_stiffness_pair_weights(s, p, eps, GD_MESH_MAX_PAIRS, w, &total);
    gd_mesh_state ms;
    assert_int_equal(gd_mesh_solve_at(mesh, 0, p, force, &ms, &err), GD_OK);
    assert_int_equal(n, ms.n_pairs);
    double ksum = 0.0;
    for (int j = 0; j < n; ++j) {
      ksum += gd_stiffness_pair_stiffness(s, p + j);
    }
    for (int j = 0; j < n; ++j) {
      const double dev = fabs(w[j] / total - ms.share[j]);
      if (node) {
        worst_node = fmax(worst_node, dev);
      } else {
        worst_off = fmax(worst_off, dev);
      }
      kappa_off = fmax(kappa_off, fabs(gd_stiffness_pair_stiffness(s, p + j) / ksum - ms.share[j]));
    }
  }
  print_message("relief %g um: load-share weights vs the load sharing: %.2e at nodes, %.2e off "
                "nodes (stiffness ratio: %.3f)\n",
                RELIEF_UM, worst_node, worst_off, kappa_off);
  assert_true(worst_node <= 1e-11);
  assert_true(worst_off <= 1e-6);
  assert_true(kappa_off > 1e-2);
  relief_case_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sum_and_shares),
      cmocka_unit_test(test_per_pair_model),
      cmocka_unit_test(test_relief_static_load),
      cmocka_unit_test(test_relief_static_load_back),
      cmocka_unit_test(test_relief_load_shares),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

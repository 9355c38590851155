/* Tooth-root stress of the pairs in contact (gd_root_track.h) on the paper's Table-1 pair
 * (Temis, Kozharinov & Kalinin 2015, Table 1) at T1 = 500 N·m.
 *
 * Closed form checked (gd_strength.h): for a normal load F_n at radius r,
 *   σ(F_n, r) = F_n cos α_n / (b m) · Y_F(r) Y_S(r),
 * and ISO 6336-3:2006 method B gives σ_F0 = F_t / (b m) · Y_F(r_en) Y_S(r_en) with the
 * tangential force at the reference circle F_t = 2 T1 / d1 = T1 / r1. The static mesh force
 * of the model is F_s = T1 / r_b1 = T1 / (r1 cos α_n) (spur: r_b = r cos α_n), so
 * F_s cos α_n = F_t exactly and a single pair carrying F_s at the outer point of single
 * contact r_en has σ = σ_F0: the ratio of the normal-force to the tangential-force
 * convention is 1/cos α_n on the force and cos α_n inside σ, i.e. exactly 1.
 * With the rectangular iso6336 model (ramp 0) the single-pair zone is the phase interval
 * [frac ε_α, 1): its pinion contact runs from the gear's outer point of single contact
 * (age frac ε_α, r2 = r_en2) to the pinion's (age 1, r1 = r_en1), where the whole F_s acts.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "test_support.h"

#include "stiffness/stiffness_impl.h" /* gd_stiffness_pair_stiffness */

#define TORQUE 500.0 /* N·m */

/* Roundoff of the closed-form identity F_s cos α_n = F_t (a few ulp through acos, pow). */
#define REL_EXACT 1e-12
/* Linear interpolation of the σ/F tables (GD_ROOT_TRACK_NODES = 2048 over ε_α). */
#define REL_TABLE 1e-7
/* How far inside its phase window the model evaluates k (GD_PHASE_WINDOW_GUARD,
 * src/dynamics/model.c): the window phase of a state exactly at a jump. */
#define WINDOW_GUARD 1e-9

typedef struct {
  gd_pair *pair;
  gd_stiffness *stiffness;
  gd_root_track *track;
} fixture;

static void make(fixture *f, const char *model, double ramp, gd_test_const_table *tab) {
  gd_error err;
  gd_pair_params pp = gd_test_paper_pair();
  assert_int_equal(gd_pair_create(&pp, &f->pair, &err), GD_OK);
  gd_stiffness_params sp = {.model = model, .ramp = ramp, .torque = TORQUE};
  if (tab != NULL) {
    sp = gd_test_constant_stiffness(tab, 3e8);
  }
  assert_int_equal(gd_stiffness_create(f->pair, &sp, &f->stiffness, &err), GD_OK);
  if (gd_root_track_create(f->pair, f->stiffness, &f->track, &err) != GD_OK) {
    fail_msg("gd_root_track_create: %s", err.message);
  }
}

static void release(fixture *f) {
  gd_root_track_destroy(&f->track);
  assert_null(f->track);
  gd_root_track_destroy(&f->track); /* NULL-safe */
  gd_stiffness_destroy(&f->stiffness);
  gd_pair_destroy(&f->pair);
}

static void assert_rel(double got, double want, double tol, const char *what) {
  if (!(fabs(got - want) <= tol * fabs(want))) {
    fail_msg("%s: got %.12g, want %.12g (rel %.3g, tol %g)", what, got, want, (got - want) / want,
             tol);
  }
}

/* Shares sum to 1, follow the pair stiffness, and the pair count matches the model's. */
static void test_shares(void **state) {
  (void)state;
  const double ramps[2] = {0.0, GD_TEST_RAMP};
  for (int r = 0; r < 2; ++r) {
    fixture f;
    make(&f, "iso6336", ramps[r], NULL);
    const double eps = gd_root_track_contact_ratio(f.track);
    assert_rel(eps, gd_pair_get_geom(f.pair)->contact_ratio, 1e-15, "eps");
    for (int i = 0; i < 1000; ++i) {
      const double p = 3.0 + ((double)i + 0.37) / 1000.0; /* avoid the exact jumps */
      gd_root_pair_load pl[GD_ROOT_TRACK_MAX_PAIRS];
      const int n = gd_root_track_pairs(f.track, p, p, 1000.0, pl);
      assert_int_equal(n, gd_stiffness_pairs_in_contact(f.stiffness, p));
      double sum = 0.0, ksum = 0.0;
      for (int j = 0; j < n; ++j) {
        sum += pl[j].share;
        ksum += gd_stiffness_pair_stiffness(f.stiffness, pl[j].age);
        assert_true(pl[j].age >= 0.0 && pl[j].age < eps);
        assert_rel(pl[j].load, 1000.0 * pl[j].share, 1e-15, "load");
      }
      assert_rel(sum, 1.0, 1e-14, "sum of shares");
      assert_rel(ksum, gd_stiffness_eval(f.stiffness, p), 1e-12, "sum of pair stiffness");
      for (int j = 0; j < n; ++j) {
        assert_rel(pl[j].share, gd_stiffness_pair_stiffness(f.stiffness, pl[j].age) / ksum, 1e-14,
                   "share");
      }
    }
    release(&f);
  }
  /* a model without pairs ("table"): equal shares among the pairs geometrically in
   * contact, ages < ε_α */
  gd_test_const_table tab;
  fixture f;
  make(&f, "table", 0.0, &tab);
  const double eps = gd_root_track_contact_ratio(f.track);
  const double fe = eps - floor(eps);
  for (int i = 0; i < 200; ++i) {
    const double p = ((double)i + 0.5) / 200.0;
    gd_root_pair_load pl[GD_ROOT_TRACK_MAX_PAIRS];
    const int n = gd_root_track_pairs(f.track, p, p, 1000.0, pl);
    assert_int_equal(n, p < fe ? (int)floor(eps) + 1 : (int)floor(eps));
    for (int j = 0; j < n; ++j) {
      assert_rel(pl[j].share, 1.0 / (double)n, 1e-15, "equal share");
    }
  }
  release(&f);
}

/* Position and radii of a pair along the path (gd_friction.h geometry, independent
 * formulas here): s = s_SAP + a p_b, r1 = √(r_b1² + s²), r2 = √(r_b2² + (|T1T2| − s)²); the
 * ends are the SAP of the pinion (the gear tip) and the pinion tip. */
static void test_positions(void **state) {
  (void)state;
  fixture f;
  make(&f, "iso6336", 0.0, NULL);
  const gd_pair_geom *g = gd_pair_get_geom(f.pair);
  const double rb1 = g->gear[GD_PINION].base_radius, rb2 = g->gear[GD_GEAR].base_radius;
  const double ra1 = g->gear[GD_PINION].tip_radius, ra2 = g->gear[GD_GEAR].tip_radius;
  const double len = g->center_distance * sin(g->operating_pressure_angle);
  gd_root_pair_load pl[GD_ROOT_TRACK_MAX_PAIRS];
  /* phase 0 seen from the window that starts there (the two-pair side): the new pair at
   * the SAP (r2 = r_a2), the old one at age 1; the window phase is 1e-9 cycle inside, which
   * moves s by 1e-9 p_b (1.2e-11 m), hence the 1e-9 tolerances */
  const int n = gd_root_track_pairs(f.track, 0.0, WINDOW_GUARD, 1.0, pl);
  assert_int_equal(n, 2);
  assert_rel(pl[0].radius[GD_GEAR], ra2, 1e-9, "gear tip at entry");
  assert_rel(pl[0].position, len - sqrt(ra2 * ra2 - rb2 * rb2), 1e-9, "s_SAP");
  assert_rel(pl[1].position, pl[0].position + g->base_pitch, 1e-13, "one base pitch later");
  assert_rel(pl[1].radius[GD_PINION], sqrt(rb1 * rb1 + pl[1].position * pl[1].position), 1e-14,
             "r1");
  const double rho2 = len - pl[1].position;
  assert_rel(pl[1].radius[GD_GEAR], sqrt(rb2 * rb2 + rho2 * rho2), 1e-14, "r2");
  /* the pinion tip is reached at age ε_α */
  const double s_tip = pl[0].position + g->contact_ratio * g->base_pitch;
  assert_rel(sqrt(rb1 * rb1 + s_tip * s_tip), ra1, 1e-9, "pinion tip at exit");
  release(&f);
}

/* Quasi-static ramp 0: a single pair carrying F_s at the outer point of single contact gives
 * exactly σ_F0 of ISO 6336-3 method B (see the header comment), and that is the maximum of
 * σ(F_s) over the mesh cycle for both gears. */
static void test_static_equals_iso_method_b(void **state) {
  (void)state;
  fixture f;
  make(&f, "iso6336", 0.0, NULL);
  gd_error err;
  const gd_pair_geom *g = gd_pair_get_geom(f.pair);
  const double fs = TORQUE / g->gear[GD_PINION].base_radius;
  const double eps = g->contact_ratio, fe = eps - floor(eps);
  const double s0[2] = {gd_test_nominal_root_stress(f.pair, GD_PINION, TORQUE),
                        gd_test_nominal_root_stress(f.pair, GD_GEAR, TORQUE)};
  print_message("Table-1 pair, T1 = %g N·m: sigma_F0 (ISO 6336-3 method B) = %.6f MPa pinion, "
                "%.6f MPa gear\n",
                TORQUE, s0[0] * 1e-6, s0[1] * 1e-6);
  /* exact path: pinion at age 1, gear at age frac ε_α */
  double sig[2];
  assert_int_equal(gd_root_track_stress_exact(f.track, 1.0, fs, sig, &err), GD_OK);
  assert_rel(sig[GD_PINION], s0[GD_PINION], REL_EXACT, "pinion at r_en1");
  assert_int_equal(gd_root_track_stress_exact(f.track, fe, fs, sig, &err), GD_OK);
  assert_rel(sig[GD_GEAR], s0[GD_GEAR], REL_EXACT, "gear at r_en2");
  /* the maximum over the cycle of σ(F = F_s), phases on a fine grid plus the two jumps seen
   * from the single-pair window (the one-sided limits of the single-pair zone) */
  double mx[2] = {0.0, 0.0};
  for (int i = 0; i <= 20000; ++i) {
    const double p = 7.0 + (double)i / 20000.0;
    double a, b;
    gd_root_track_max(f.track, p, p, fs, &a, &b);
    mx[0] = fmax(mx[0], a);
    mx[1] = fmax(mx[1], b);
  }
  double a, b;
  /* left of the entry: age 1⁻ alone; right of the exit: age fe⁺ alone */
  gd_root_track_max(f.track, 8.0, 8.0 - WINDOW_GUARD, fs, &a, &b);
  mx[0] = fmax(mx[0], a);
  gd_root_track_max(f.track, 7.0 + fe, 7.0 + fe + WINDOW_GUARD, fs, &a, &b);
  mx[1] = fmax(mx[1], b);
  assert_rel(mx[0], s0[0], REL_TABLE, "max pinion root stress over the cycle");
  assert_rel(mx[1], s0[1], REL_TABLE, "max gear root stress over the cycle");
  /* the same instants from the two-pair windows are the other side: the load is shared */
  gd_root_track_max(f.track, 8.0, 8.0 + WINDOW_GUARD, fs, &a, &b);
  assert_true(a < 0.75 * s0[0]);
  gd_root_track_max(f.track, 7.0 + fe, 7.0 + fe - WINDOW_GUARD, fs, &a, &b);
  assert_true(b < 0.75 * s0[1]);
  release(&f);
}

/* Tables against the exact evaluation, and the working flank only. */
static void test_table_and_flank(void **state) {
  (void)state;
  fixture f;
  make(&f, "iso6336", GD_TEST_RAMP, NULL);
  gd_error err;
  double worst = 0.0;
  for (int i = 0; i < 997; ++i) {
    const double p = 11.0 + ((double)i + 0.123) / 997.0;
    gd_root_pair_load pl[GD_ROOT_TRACK_MAX_PAIRS];
    const int n = gd_root_track_pairs(f.track, p, p, 20000.0, pl);
    for (int j = 0; j < n; ++j) {
      double ex[2];
      assert_int_equal(gd_root_track_stress_exact(f.track, pl[j].age, pl[j].load, ex, &err), GD_OK);
      for (int k = 0; k < 2; ++k) {
        if (ex[k] > 0.0) {
          worst = fmax(worst, fabs(pl[j].sigma[k] - ex[k]) / ex[k]);
        }
      }
    }
  }
  print_message("largest relative table error %.3g\n", worst);
  assert_true(worst < REL_TABLE);
  /* contact loss and back-flank contact (F <= 0) load no working flank */
  double a = 1.0, b = 1.0;
  gd_root_track_max(f.track, 0.3, 0.3, -5000.0, &a, &b);
  assert_true(a == 0.0 && b == 0.0);
  gd_root_pair_load pl[GD_ROOT_TRACK_MAX_PAIRS];
  const int n = gd_root_track_pairs(f.track, 0.3, 0.3, 0.0, pl);
  for (int j = 0; j < n; ++j) {
    assert_true(pl[j].sigma[0] == 0.0 && pl[j].sigma[1] == 0.0 && pl[j].load == 0.0);
  }
  assert_int_equal(gd_root_track_create(NULL, f.stiffness, NULL, &err), GD_EINVAL);
  release(&f);
}

/* Root stress expected for the tooth that entered at entry_phase, at the state of a model
 * observation, from the pairs on the side of the jump where the model evaluated k (its
 * window phase): the pairs of ages frac(window_phase) + j < ε_α share F in proportion to
 * their stiffness (equally for a model without pairs), and the tooth is the pair whose age
 * is phase − entry_phase (0 if no pair on that side has it). Independent of the tracker's
 * tables: gd_root_track_stress_exact at the pair's age and load. */
static void expected_tracked(const fixture *f, const gd_model_obs *o, double entry_phase,
                             double sigma[2]) {
  const double eps = gd_root_track_contact_ratio(f->track);
  const double w = o->window_phase - floor(o->window_phase);
  double k[GD_ROOT_TRACK_MAX_PAIRS], ksum = 0.0;
  int n = 0;
  for (double a = w; a < eps; a += 1.0, ++n) {
    const double kj = gd_stiffness_pair_stiffness(f->stiffness, a);
    k[n] = kj >= 0.0 ? kj : 1.0; /* −1: the model does not resolve pairs */
    ksum += k[n];
  }
  sigma[GD_PINION] = 0.0;
  sigma[GD_GEAR] = 0.0;
  const double age = o->mesh_phase - entry_phase;
  for (int j = 0; j < n; ++j) {
    if (fabs(w + (double)j - age) < 1e-6) {
      gd_error err;
      assert_int_equal(
          gd_root_track_stress_exact(f->track, w + (double)j, o->force * k[j] / ksum, sigma, &err),
          GD_OK);
    }
  }
}

/* The tracked teeth at a pair entry and at a pair exit, observed from the model on both
 * sides of the jump (the windows that end and that start there, as the steady-state runner
 * sets them): the tracker takes the side from the observation's window phase, so the
 * stress is the one of the pair loads on that side. With the rectangular iso6336 model k
 * and F jump there; with a constant table the pair count alone changes (one pair carries F
 * on the single-pair side, two share it on the other), which the tracker could not tell
 * from the stiffness. */
static void test_sides_from_model_window(void **state) {
  (void)state;
  gd_test_const_table tab;
  const char *models[2] = {"iso6336", "table"};
  for (int mi = 0; mi < 2; ++mi) {
    fixture f;
    make(&f, models[mi], 0.0, mi == 1 ? &tab : NULL);
    gd_model *m = NULL;
    gd_error err;
    const gd_model_params mp = gd_test_model_params();
    assert_int_equal(gd_model_create(f.pair, f.stiffness, &mp, &m, &err), GD_OK);
    const double eps = gd_root_track_contact_ratio(f.track), fe = eps - floor(eps);
    const double n_entry = 6.0;
    /* at the entry n_entry the tooth of entry n_entry − 1 is at age 1 (it carries F alone
     * just before), the tooth of entry n_entry at age 0; at the exit n_entry + fe the tooth
     * of entry n_entry − 1 leaves (age ε_α) */
    const struct {
      double phase, lo, mid, hi;
    } jumps[2] = {{n_entry, n_entry - 1.0 + fe, n_entry, n_entry + fe},
                  {n_entry + fe, n_entry, n_entry + fe, n_entry + 1.0}};
    for (int ji = 0; ji < 2; ++ji) {
      /* the state exactly at the jump (phase0 = the jump, t = 0: no rounding of the phase) */
      assert_int_equal(gd_model_set_operating_point(m, 3000.0 * GD_TEST_RPM, jumps[ji].phase),
                       GD_OK);
      double y[GD_MODEL_DIM];
      gd_model_static_state(m, y);
      gd_model_sync_contact(m, 0.0, y);
      double tracked[2][2][2]; /* [side][tooth][gear] */
      for (int side = 0; side < 2; ++side) {
        if (side == 0) {
          gd_model_set_phase_window(m, jumps[ji].lo, jumps[ji].mid);
        } else {
          gd_model_set_phase_window(m, jumps[ji].mid, jumps[ji].hi);
        }
        gd_model_obs o;
        gd_model_observe(m, 0.0, y, &o);
        assert_true(o.mesh_phase == jumps[ji].phase);
        assert_true(side == 0 ? o.window_phase < o.mesh_phase : o.window_phase > o.mesh_phase);
        assert_true(fabs(o.window_phase - o.mesh_phase) <= 2.0 * WINDOW_GUARD);
        assert_true(o.force > 0.0);
        for (int tooth = 0; tooth < 2; ++tooth) {
          const double entry = n_entry - 1.0 + (double)tooth;
          double got[2], want[2];
          gd_root_track_tracked(f.track, entry, o.mesh_phase, o.window_phase, o.force, got);
          expected_tracked(&f, &o, entry, want);
          for (int g = 0; g < 2; ++g) {
            if (want[g] == 0.0) {
              if (got[g] != 0.0) {
                fail_msg("%s, %s, %s side, tooth of entry %g, gear %d: got %.9g, want 0",
                         models[mi], ji == 0 ? "entry" : "exit", side == 0 ? "left" : "right",
                         entry, g, got[g]);
              }
            } else {
              assert_rel(got[g], want[g], REL_TABLE, "tracked tooth on the window's side");
            }
            tracked[side][tooth][g] = got[g];
          }
        }
        /* the sweep's maximum over the pairs from the same observation (rounded differently:
         * F w_j / Σw there, F (w_j / Σw) in the pairs) */
        double mx[2];
        gd_root_track_observe(f.track, &o, &mx[GD_PINION], &mx[GD_GEAR]);
        for (int g = 0; g < 2; ++g) {
          const double t = fmax(tracked[side][0][g], tracked[side][1][g]);
          if (!(mx[g] >= t * (1.0 - REL_EXACT))) {
            fail_msg("%s: max %.17g below the tracked %.17g", models[mi], mx[g], t);
          }
        }
      }
      /* the two sides differ for one of the teeth (iso6336: the pair entering or leaving;
       * its mate keeps k_pair x), so the test sees which side the tracker took */
      for (int g = 0; g < 2; ++g) {
        int differ = 0;
        for (int tooth = 0; tooth < 2; ++tooth) {
          const double l = tracked[0][tooth][g], r = tracked[1][tooth][g];
          differ |= fabs(l - r) > 0.1 * fmax(l, r);
        }
        assert_true(differ);
      }
    }
    gd_model_destroy(&m);
    release(&f);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shares),
      cmocka_unit_test(test_positions),
      cmocka_unit_test(test_static_equals_iso_method_b),
      cmocka_unit_test(test_table_and_flank),
      cmocka_unit_test(test_sides_from_model_window),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

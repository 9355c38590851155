/* Friction on the back flank (docs/theory.md "Friction on the back flank"), lumped and
 * per-pair contact, against an independent vector computation in the plane of the gears.
 *
 * Independent route (plane mechanics, no use of the model's mirror rule): centres O1 = 0 and
 * O2 = (a_w, 0); the working line of action touches the pinion base circle at
 * T1 = r_b1 (cos α_w, sin α_w) and runs in the direction e = (sin α_w, −cos α_w) towards T2;
 * the back line is its mirror image about the line of centres. The pinion turns clockwise
 * (ω1 = −Ω1 about z), so that its working contact runs from T1 towards T2 as the model's age
 * does, the gear counter-clockwise at Ω1 r_b1 / r_b2. At a contact point C the surface
 * velocities are v_i = ω_i ẑ × (C − O_i); friction on the pinion is −µ F (v1 − v2)/|v1 − v2|
 * (the sliding lies along the common tangent), on the gear the opposite; the moments about
 * the centres are taken as cross products. In the model's signs (docs/theory.md "Friction
 * moments") M_f1 is the pinion's friction moment against its rotation, (C × f1)·ẑ, and M_f2
 * the gear's in its rotation, ((C − O2) × f2)·ẑ; the power is µ F |v1 − v2|.
 *
 * 1. Working flank, single contact: gd_friction_eval against the vector route (checks the
 *    route's conventions; 1e-12 relative).
 * 2. Lumped model held at x = −j_n − 10 µm (back-flank contact, rates 0): where one back pair
 *    is in contact (back age b = frac(p + δ) >= ε − 1, δ = gd_model_back_offset, tested in
 *    test_per_pair.c) the observed friction moments and power equal the vector route at that
 *    pair's contact point ρ1 = s_A + (ε − b) p_b on the back line with F = −F_mesh (1e-12);
 *    at every phase the power equals M_f1 Ω1 − M_f2 Ω2 (1e-12).
 * 3. Per-pair model in the same state: at every phase the friction is the sum of the vector
 *    route over the loaded back pairs, each at its own age and force
 *    (gd_model_observe_pairs), including the phases with two back pairs (1e-12).
 * µ is constant (friction.model: constant, 0.05), so µ itself is not under test here (that is
 * test_friction.c); the positions, lever arms and signs are.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "test_support.h"

#define MU 0.05
#define BACK_DX 10e-6 /* m: back-flank compression of the held state */
#define PHASES 97
#define REL_TOL 1e-12

typedef struct {
  double rb1, rb2, aw, alpha_w, s_start, pb, eps;
} plane;

static plane plane_of(const gd_pair *pair) {
  const gd_pair_geom *g = gd_pair_get_geom(pair);
  plane p;
  p.rb1 = g->gear[GD_PINION].base_radius;
  p.rb2 = g->gear[GD_GEAR].base_radius;
  p.aw = g->center_distance;
  p.alpha_w = g->operating_pressure_angle;
  const double ra2 = g->gear[GD_GEAR].tip_radius;
  p.s_start = p.aw * sin(p.alpha_w) - sqrt(ra2 * ra2 - p.rb2 * p.rb2);
  p.pb = g->base_pitch;
  p.eps = g->contact_ratio;
  return p;
}

/* Friction of a contact at distance rho1 from the pinion's tangent point on the working
 * (back = 0) or back line (back = 1), normal force f > 0, pinion speed omega (rad/s). */
static void vector_friction(const plane *p, int back, double rho1, double omega, double f,
                            double *m1, double *m2, double *power) {
  const double sg = back ? -1.0 : 1.0; /* mirror: y → −y */
  const double t1x = p->rb1 * cos(p->alpha_w), t1y = sg * p->rb1 * sin(p->alpha_w);
  const double ex = sin(p->alpha_w), ey = -sg * cos(p->alpha_w);
  const double cx = t1x + rho1 * ex, cy = t1y + rho1 * ey;
  const double w1 = -omega, w2 = omega * p->rb1 / p->rb2;
  /* ω ẑ × (x, y) = ω (−y, x) */
  const double v1x = -w1 * cy, v1y = w1 * cx;
  const double v2x = -w2 * cy, v2y = w2 * (cx - p->aw);
  const double sx = v1x - v2x, sy = v1y - v2y;
  const double vs = sqrt(sx * sx + sy * sy);
  const double f1x = vs > 0.0 ? -MU * f * sx / vs : 0.0;
  const double f1y = vs > 0.0 ? -MU * f * sy / vs : 0.0;
  *m1 = cx * f1y - cy * f1x;
  *m2 = (cx - p->aw) * (-f1y) - cy * (-f1x);
  *power = MU * f * vs;
}

static void assert_close(double got, double want, double scale) {
  if (!(fabs(got - want) <= REL_TOL * scale)) {
    fail_msg("%.17g vs %.17g (scale %g)", got, want, scale);
  }
}

static void make_case(gd_test_case *c, gd_contact_model cm) {
  gd_pair_params pp = gd_test_paper_pair();
  gd_stiffness_params sp = gd_test_iso6336(GD_TEST_RAMP);
  gd_model_params mp = gd_test_model_params();
  mp.te_amplitude = 0.0;
  mp.contact_model = cm;
  mp.friction = (gd_friction_params){"constant", MU, 0.0, 0.0};
  gd_test_case_make(c, &pp, &sp, &mp);
}

static void test_working_flank_route(void **state) {
  (void)state;
  gd_test_case c;
  make_case(&c, GD_CONTACT_MODEL_LUMPED);
  const plane p = plane_of(c.pair);
  const double omega = 1000.0 * GD_TEST_RPM, f = 5000.0;
  const gd_friction *fr = gd_model_friction(c.model);
  int n = 0;
  for (int i = 0; i < PHASES; ++i) {
    const double w = ((double)i + 0.5) / PHASES;
    if (w + 1.0 < p.eps) {
      continue; /* two pairs */
    }
    gd_friction_eval_result r;
    gd_friction_eval(fr, w, omega, f, &r);
    double m1, m2, pw;
    vector_friction(&p, 0, p.s_start + w * p.pb, omega, f, &m1, &m2, &pw);
    const double scale = MU * f * p.rb2;
    assert_close(r.moment1, m1, scale);
    assert_close(r.moment2, m2, scale);
    assert_close(r.power, pw, pw);
    ++n;
  }
  assert_true(n > 10);
  gd_test_case_free(&c);
}

/* The model observed in the held back-flank state at phase p (t, y returned for more
 * observations). */
static void observe_back(const gd_test_case *c, double p, double *t, double *y,
                         gd_model_obs *o) {
  const double rb1 = gd_pair_get_geom(c->pair)->gear[GD_PINION].base_radius;
  const double jn = gd_pair_get_params(c->pair)->backlash;
  *t = p / gd_model_mesh_frequency(c->model);
  y[0] = (-jn - BACK_DX) / rb1;
  y[1] = 0.0;
  y[2] = 0.0;
  y[3] = 0.0;
  gd_model_sync_contact(c->model, *t, y);
  gd_model_observe(c->model, *t, y, o);
}

static void test_lumped_back_flank(void **state) {
  (void)state;
  gd_test_case c;
  make_case(&c, GD_CONTACT_MODEL_LUMPED);
  const double omega = 1000.0 * GD_TEST_RPM;
  gd_model_set_operating_point(c.model, omega, 0.0);
  const plane p = plane_of(c.pair);
  const double delta = gd_model_back_offset(c.model);
  int single = 0;
  for (int i = 0; i < PHASES; ++i) {
    const double ph = 7.0 + ((double)i + 0.5) / PHASES;
    double t, y[GD_MODEL_DIM];
    gd_model_obs o;
    observe_back(&c, ph, &t, y, &o);
    assert_int_equal(o.contact, GD_CONTACT_BACK);
    assert_true(o.force < 0.0);
    const double f = -o.force;
    const double scale = MU * f * p.rb2;
    const double w2 = omega * p.rb1 / p.rb2;
    assert_close(o.friction_power, o.friction_moment1 * omega - o.friction_moment2 * w2,
                 scale * omega);
    assert_true(o.friction_power > 0.0);
    const double b = ph + delta - floor(ph + delta);
    if (b + 1.0 < p.eps) {
      continue; /* two back pairs: shared by the stiffness model, see the per-pair test */
    }
    double m1, m2, pw;
    vector_friction(&p, 1, p.s_start + (p.eps - b) * p.pb, omega, f, &m1, &m2, &pw);
    assert_close(o.friction_moment1, m1, scale);
    assert_close(o.friction_moment2, m2, scale);
    assert_close(o.friction_power, pw, pw);
    ++single;
  }
  assert_true(single > 10);
  gd_test_case_free(&c);
}

static void test_per_pair_back_flank(void **state) {
  (void)state;
  gd_test_case c;
  make_case(&c, GD_CONTACT_MODEL_PER_PAIR);
  const double omega = 1000.0 * GD_TEST_RPM;
  gd_model_set_operating_point(c.model, omega, 0.0);
  const plane p = plane_of(c.pair);
  int doubles = 0;
  for (int i = 0; i < PHASES; ++i) {
    const double ph = 7.0 + ((double)i + 0.5) / PHASES;
    double t, y[GD_MODEL_DIM];
    gd_model_obs o;
    observe_back(&c, ph, &t, y, &o);
    gd_pair_obs po[2 * GD_FRICTION_MAX_PAIRS];
    const size_t n = gd_model_observe_pairs(c.model, t, y, po, 2 * GD_FRICTION_MAX_PAIRS);
    double m1 = 0.0, m2 = 0.0, pw = 0.0;
    int loaded = 0;
    for (size_t k = 0; k < n; ++k) {
      assert_false(!po[k].back && po[k].loaded && po[k].force > 0.0); /* no working load */
      if (!po[k].back || !po[k].loaded || !(po[k].force < 0.0)) {
        continue;
      }
      double a1, a2, ap;
      vector_friction(&p, 1, p.s_start + (p.eps - po[k].age) * p.pb, omega, -po[k].force, &a1,
                      &a2, &ap);
      m1 += a1;
      m2 += a2;
      pw += ap;
      ++loaded;
    }
    assert_true(loaded >= 1);
    doubles += loaded == 2;
    const double scale = MU * fabs(o.force) * p.rb2;
    assert_close(o.friction_moment1, m1, scale);
    assert_close(o.friction_moment2, m2, scale);
    assert_close(o.friction_power, pw, pw);
  }
  assert_true(doubles > 10);
  gd_test_case_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_working_flank_route),
      cmocka_unit_test(test_lumped_back_flank),
      cmocka_unit_test(test_per_pair_back_flank),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

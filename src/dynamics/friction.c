/* Friction front end: law lookup by name, create/destroy, and the per-instant sum over the
 * tooth pairs in contact (called in the ODE right-hand side: no allocation, a few pow()).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/sort.h"
#include "dynamics/friction_impl.h"
#include "stiffness/stiffness_impl.h"

/* The method table. Keep GD_FRICTION_TYPE_NAMES (friction_impl.h) in the same order. */
static const gd_friction_type *const gd_friction_types[] = {
    &gd_friction_type_none,
    &gd_friction_type_constant,
    &gd_friction_type_xu_kahraman,
};
static const size_t gd_friction_n_types = sizeof gd_friction_types / sizeof gd_friction_types[0];

const gd_friction_type *gd_friction_type_find(const char *name) {
  if (name == NULL) {
    return &gd_friction_type_none;
  }
  for (size_t i = 0; i < gd_friction_n_types; ++i) {
    if (strcmp(gd_friction_types[i]->name, name) == 0) {
      return gd_friction_types[i];
    }
  }
  return NULL;
}

const char *gd_friction_type_names(void) { return GD_FRICTION_TYPE_NAMES; }

double gd_friction_type_coefficient(const gd_friction_type *t, const gd_friction_params *p,
                                    const gd_contact_kin *c) {
  gd_friction_law law = {0};
  t->prepare(p, &law);
  return t->coefficient(&law, c);
}

gd_status gd_friction_create(const gd_pair *pair, const gd_stiffness *stiffness,
                             const gd_friction_params *params, gd_friction **out, gd_error *err) {
  if (out == NULL) {
    return gd_error_set(err, GD_EINVAL, "gd_friction_create: out is NULL");
  }
  *out = NULL;
  if (pair == NULL || stiffness == NULL || params == NULL) {
    return gd_error_set(err, GD_EINVAL, "gd_friction_create: NULL argument");
  }
  const gd_friction_type *type = gd_friction_type_find(params->model);
  if (type == NULL) {
    return gd_error_set(err, GD_EINPUT, "friction.model: unknown model '%s' (known: %s)",
                        params->model, GD_FRICTION_TYPE_NAMES);
  }
  if (type == &gd_friction_type_constant &&
      (!(params->coefficient >= 0.0) || !isfinite(params->coefficient))) {
    return gd_error_set(err, GD_EINPUT, "friction.coefficient: expected a number >= 0, got %g",
                        params->coefficient);
  }
  if (type == &gd_friction_type_xu_kahraman) {
    if (!(params->oil_viscosity > 0.0) || !isfinite(params->oil_viscosity)) {
      return gd_error_set(err, GD_EINPUT,
                          "friction.oil_viscosity_mPas: expected a number > 0, got %g",
                          params->oil_viscosity * 1e3);
    }
    if (!(params->roughness >= 0.0) || !isfinite(params->roughness)) {
      return gd_error_set(err, GD_EINPUT, "friction.roughness_um: expected a number >= 0, got %g",
                          params->roughness * 1e6);
    }
  }
  gd_contact_path path;
  gd_status st = gd_contact_path_init(pair, &path, err);
  if (st != GD_OK) {
    return st;
  }
  if (path.contact_ratio >= (double)GD_FRICTION_MAX_PAIRS) {
    return gd_error_set(err, GD_EINPUT, "friction: contact ratio %g above the supported %d",
                        path.contact_ratio, GD_FRICTION_MAX_PAIRS);
  }
  gd_friction *f = calloc(1, sizeof *f);
  if (f == NULL) {
    return gd_error_set(err, GD_ENOMEM, "gd_friction_create: out of memory");
  }
  f->type = type;
  f->params = *params;
  f->params.model = type->name;
  type->prepare(&f->params, &f->law);
  f->stiffness = stiffness;
  f->path = path;
  f->max_pairs = (int)ceil(path.contact_ratio);
  /* Non-smooth phases: entry of a pair (0), exit of the oldest (frac ε), pitch point. */
  double bp[3] = {0.0, path.contact_ratio - floor(path.contact_ratio), path.pitch_phase};
  const size_t n = gd_sort_unique(bp, 3);
  memcpy(f->breakpoints, bp, n * sizeof bp[0]);
  f->n_breakpoints = n;
  *out = f;
  return GD_OK;
}

void gd_friction_destroy(gd_friction **f) {
  if (f == NULL || *f == NULL) {
    return;
  }
  free(*f);
  *f = NULL;
}

const char *gd_friction_name(const gd_friction *f) { return f->type->name; }
int gd_friction_is_none(const gd_friction *f) { return f->type == &gd_friction_type_none; }
const gd_contact_path *gd_friction_path(const gd_friction *f) { return &f->path; }

size_t gd_friction_breakpoints(const gd_friction *f, const double **phases) {
  if (phases != NULL) {
    *phases = f->breakpoints;
  }
  return f->n_breakpoints;
}

/* Stiffness weights of the pairs in contact at wrapped phase w (pair j entered w + j cycles
 * ago, one table lookup for all of them); returns their count. A model that does not know
 * its pairs (table) shares equally. */
static int pair_weights(const gd_friction *f, double w, double *weight, double *total) {
  return gd_stiffness_pair_weights(f->stiffness, w, f->path.contact_ratio, f->max_pairs, weight,
                                   total);
}

static double sign_of(double v) { return (v > 0.0) - (v < 0.0); }

gd_status gd_friction_set_speed(gd_friction *f, double pinion_speed, double max_pair_load) {
  if (f == NULL || !(pinion_speed > 0.0) || !(max_pair_load > 0.0)) {
    return GD_EINVAL;
  }
  f->tab_speed = 0.0;
  if (!f->type->tabulate) {
    return GD_OK;
  }
  if (f->type->speed_power_law && f->tab_ref_speed > 0.0 && f->tab_load == max_pair_load) {
    /* µ ∝ Ω^e at every node: the table of the first speed, scaled (a sweep changes only the
     * speed; building the table costs ~17 000 evaluations of the law) */
    f->tab_scale = pow(pinion_speed / f->tab_ref_speed, f->type->speed_exponent);
    f->tab_speed = pinion_speed;
    return GD_OK;
  }
  const gd_contact_path *path = &f->path;
  f->tab_ds[0] = (path->s_pitch - path->s_start) / (double)GD_FRICTION_TAB_S;
  f->tab_ds[1] = (path->s_end - path->s_pitch) / (double)GD_FRICTION_TAB_S;
  f->tab_q_max = sqrt(max_pair_load);
  f->tab_dq = f->tab_q_max / (double)GD_FRICTION_TAB_Q;
  f->tab_inv_ds[0] = 1.0 / f->tab_ds[0];
  f->tab_inv_ds[1] = 1.0 / f->tab_ds[1];
  f->tab_inv_dq = 1.0 / f->tab_dq;
  for (int i = 0; i <= 2 * GD_FRICTION_TAB_S; ++i) {
    const double s = i <= GD_FRICTION_TAB_S
                         ? path->s_start + (double)i * f->tab_ds[0]
                         : path->s_pitch + (double)(i - GD_FRICTION_TAB_S) * f->tab_ds[1];
    gd_contact_kin c;
    gd_contact_kinematics(path, i == GD_FRICTION_TAB_S ? path->s_pitch : s, pinion_speed, 0.0, &c);
    const double ph_per_q = sqrt(path->pressure_coeff / c.eff_radius); /* Ph = q · this */
    for (int k = 0; k <= GD_FRICTION_TAB_Q; ++k) {
      c.pressure = (double)k * f->tab_dq * ph_per_q;
      f->tab[i][k] = f->type->coefficient(&f->law, &c);
    }
  }
  f->tab_speed = pinion_speed;
  f->tab_ref_speed = pinion_speed;
  f->tab_load = max_pair_load;
  f->tab_scale = 1.0;
  return GD_OK;
}

/* µ from the table at position s (m from T1) and q = √(pair load) (<= tab_q_max): bilinear.
 * Inline and without libm calls (fmin/fmax are calls without -ffinite-math-only): this runs
 * for every pair at every right-hand side. */
static inline double table_mu(const gd_friction *f, double s, double q) {
  const gd_contact_path *path = &f->path;
  double x;
  int lo, hi;
  if (s <= path->s_pitch) {
    x = (s - path->s_start) * f->tab_inv_ds[0];
    lo = 0;
    hi = GD_FRICTION_TAB_S;
  } else {
    x = (double)GD_FRICTION_TAB_S + (s - path->s_pitch) * f->tab_inv_ds[1];
    lo = GD_FRICTION_TAB_S;
    hi = 2 * GD_FRICTION_TAB_S;
  }
  x = x < (double)lo ? (double)lo : (x > (double)hi ? (double)hi : x);
  int i = (int)x;
  if (i >= hi) {
    i = hi - 1;
  }
  const double u = x - (double)i;
  const double y = q * f->tab_inv_dq;
  int k = (int)y;
  if (k >= GD_FRICTION_TAB_Q) {
    k = GD_FRICTION_TAB_Q - 1;
  }
  const double v = y - (double)k;
  const double *r0 = f->tab[i], *r1 = f->tab[i + 1];
  return f->tab_scale * ((1.0 - u) * ((1.0 - v) * r0[k] + v * r0[k + 1]) +
                         u * ((1.0 - v) * r1[k] + v * r1[k + 1]));
}

/* µ for a contact: bilinear in the table when it serves (same speed, pressure in range),
 * else the law itself. */
static double friction_mu(const gd_friction *f, double pinion_speed, const gd_contact_kin *c) {
  const double q = sqrt(c->load);
  if (f->tab_speed != pinion_speed || !(q <= f->tab_q_max)) {
    return f->type->coefficient(&f->law, c);
  }
  return table_mu(f, c->position, q);
}

/* Adds the friction force ff of a pair at radii rho1, rho2 with µ = mu to out. */
static inline void add_force(double mu, double load, double rho1, double rho2, double sliding,
                             gd_friction_eval_result *out) {
  const double ff = mu * load * sign_of(sliding); /* friction force on the pinion's flank
                                                     opposes u1 − u2 */
  out->moment1 += ff * rho1;
  out->moment2 += ff * rho2;
  out->power += mu * load * fabs(sliding);
}

/* µ of the law itself for a tabulated law outside its table (a pair load above it). */
static __attribute__((noinline)) double law_mu(const gd_friction *f, double s,
                                               double pinion_speed, double load) {
  gd_contact_kin c;
  gd_contact_kinematics(&f->path, s, pinion_speed, load, &c);
  return f->type->coefficient(&f->law, &c);
}

/* add_pair without the table (no table at this speed, or no load): out of line, so that
 * the tabulated case inlines into the right-hand side's loop. */
static __attribute__((noinline)) void add_pair_untabulated(const gd_friction *f, double s,
                                                           double pinion_speed, double load,
                                                           gd_friction_eval_result *out) {
  const gd_contact_path *path = &f->path;
  double mu, rho1, rho2, sliding;
  if (f->type->uses_contact) {
    gd_contact_kin c;
    gd_contact_kinematics(path, s, pinion_speed, load, &c);
    rho1 = c.rho1;
    rho2 = c.rho2;
    sliding = c.sliding;
    load = c.load;
    mu = friction_mu(f, pinion_speed, &c);
  } else {
    /* only what the moments and the power need */
    gd_contact_kin c;
    c.rho1 = rho1 = s;
    c.rho2 = rho2 = path->line_length - s;
    c.sliding = sliding = pinion_speed * (rho1 - path->speed_ratio * rho2);
    c.load = load;
    mu = f->type->coefficient(&f->law, &c);
  }
  add_force(mu, load, rho1, rho2, sliding, out);
}

/* Adds the friction of pair j (age w + j) carrying `load` N to out. */
static inline void add_pair(const gd_friction *f, double w, int j, double pinion_speed,
                            double load, gd_friction_eval_result *out) {
  const gd_contact_path *path = &f->path;
  const double s = path->s_start + (w + (double)j) * path->base_pitch;
  if (!(f->tab_speed == pinion_speed && load > 0.0)) {
    add_pair_untabulated(f, s, pinion_speed, load, out);
    return;
  }
  /* the tabulated law: only the radii and the sliding velocity (computed as
   * gd_contact_kinematics does, same roundings) and √F_j */
  const double rho1 = s;
  const double rho2 = path->line_length - s;
  const double sliding = pinion_speed * rho1 - pinion_speed * path->speed_ratio * rho2;
  const double q = sqrt(load);
  const double mu = q <= f->tab_q_max ? table_mu(f, s, q) : law_mu(f, s, pinion_speed, load);
  add_force(mu, load, rho1, rho2, sliding, out);
}

/* gd_friction_eval at wrapped phase w with the pairs' weights given (n pairs, Σ = total). */
static inline void eval_weighted(const gd_friction *f, double w, double pinion_speed,
                                 double mesh_force, const double *weight, int n, double total,
                                 gd_friction_eval_result *out) {
  out->moment1 = 0.0;
  out->moment2 = 0.0;
  out->power = 0.0;
  out->pairs = n;
  if (!(mesh_force > 0.0) || !(total > 0.0)) {
    return;
  }
  const double per_weight = mesh_force / total;
  gd_friction_eval_result sum = {0.0, 0.0, 0.0, n}; /* local: see gd_friction_eval_loads */
  for (int j = 0; j < n; ++j) {
    add_pair(f, w, j, pinion_speed, weight[j] * per_weight, &sum);
  }
  *out = sum;
}

void gd_friction_eval(const gd_friction *f, double phase, double pinion_speed, double mesh_force,
                      gd_friction_eval_result *out) {
  const double w = gd_phase_wrap(phase);
  double weight[GD_FRICTION_MAX_PAIRS];
  double total = 0.0;
  const int n = pair_weights(f, w, weight, &total);
  eval_weighted(f, w, pinion_speed, mesh_force, weight, n, total, out);
}

void gd_friction_eval_kappa(const gd_friction *f, double phase, double pinion_speed,
                            double mesh_force, const double *kappa, int n_kappa,
                            gd_friction_eval_result *out) {
  const double w = gd_phase_wrap(phase);
  int n = 0; /* the pairs gd_stiffness_pair_weights counts */
  while (n < f->max_pairs && w + (double)n < f->path.contact_ratio) {
    ++n;
  }
  if (n > n_kappa) {
    gd_friction_eval(f, phase, pinion_speed, mesh_force, out);
    return;
  }
  double weight[GD_FRICTION_MAX_PAIRS];
  double total = 0.0;
  for (int j = 0; j < n; ++j) { /* gd_stiffness_pair_weights' rule */
    weight[j] = kappa[j] < 0.0 ? 1.0 : kappa[j];
    total += weight[j];
  }
  eval_weighted(f, w, pinion_speed, mesh_force, weight, n, total, out);
}

void gd_friction_eval_loads(const gd_friction *f, double phase, double pinion_speed,
                            const double *load, int n, gd_friction_eval_result *out) {
  /* a local sum (registers, no stores through out per pair), the same additions in the
   * same order */
  gd_friction_eval_result sum = {0.0, 0.0, 0.0, 0};
  const double w = gd_phase_wrap(phase);
  for (int j = 0; j < n && j < GD_FRICTION_MAX_PAIRS; ++j) {
    if (w + (double)j >= f->path.contact_ratio) {
      break;
    }
    if (load[j] > 0.0) {
      add_pair(f, w, j, pinion_speed, load[j], &sum);
      sum.pairs++;
    }
  }
  *out = sum;
}

int gd_friction_pair(const gd_friction *f, double phase, double pinion_speed, double mesh_force,
                     int j, gd_contact_kin *out, double *mu) {
  const double w = gd_phase_wrap(phase);
  double weight[GD_FRICTION_MAX_PAIRS];
  double total = 0.0;
  const int n = pair_weights(f, w, weight, &total);
  if (j < 0 || j >= n) {
    return 0;
  }
  const double share = total > 0.0 ? weight[j] / total : 0.0;
  const double s = f->path.s_start + (w + (double)j) * f->path.base_pitch;
  gd_contact_kinematics(&f->path, s, pinion_speed, mesh_force * share, out);
  if (mu != NULL) {
    *mu = friction_mu(f, pinion_speed, out);
  }
  return 1;
}

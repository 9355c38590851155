/* Helpers shared by the config tests: temporary folders and files (on test_tmpdir.h), config
 * comparison.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_TEST_CONFIG_COMMON_H
#define GD_TEST_CONFIG_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "geardyn/gd_config.h"
#include "test_tmpdir.h"

/* A mkdtemp folder under $TMPDIR or /tmp; removed with its files by tmp_cleanup. */
typedef struct {
  char dir[256];
} tmp_dir;

static inline int tmp_make(tmp_dir *t) {
  return gd_test_tmpdir_make(t->dir, sizeof t->dir, "gd_test_config_") == 0;
}

/* Writes text to dir/name; path receives the full path. */
static inline int tmp_write(const tmp_dir *t, const char *name, const char *text, char *path,
                     size_t size) {
  snprintf(path, size, "%s/%s", t->dir, name);
  FILE *f = fopen(path, "w");
  if (f == NULL) {
    return 0;
  }
  int ok = fputs(text, f) >= 0;
  return fclose(f) == 0 && ok;
}

static inline void tmp_cleanup(const tmp_dir *t) { (void)gd_test_tmpdir_remove(t->dir); }

/* Field-by-field equality of two configs, ignoring `source` and the table arrays' addresses
 * (their contents are compared). Returns the name of the first differing field or NULL. */
static inline const char *config_diff(const gd_config *a, const gd_config *b) {
#define GD_CMP(f)          \
  if (a->f != b->f) {      \
    return #f;             \
  }
#define GD_CMPS(f)                 \
  if (strcmp(a->f, b->f) != 0) {   \
    return #f;                     \
  }
  GD_CMPS(name);
  GD_CMP(pair.module);
  GD_CMP(pair.pressure_angle);
  GD_CMP(pair.face_width);
  GD_CMP(pair.backlash);
  GD_CMP(pair.center_distance);
  GD_CMP(pair.material.youngs_modulus);
  GD_CMP(pair.material.poisson_ratio);
  GD_CMP(pair.material.density);
  for (int i = 0; i < 2; i++) {
    GD_CMP(pair.gear[i].teeth);
    GD_CMP(pair.gear[i].profile_shift);
    GD_CMP(pair.gear[i].addendum_coeff);
    GD_CMP(pair.gear[i].dedendum_coeff);
    GD_CMP(pair.gear[i].root_radius_coeff);
    GD_CMP(pair.gear[i].bore_diameter);
    GD_CMP(pair.gear[i].inertia);
  }
  GD_CMP(model.torque);
  GD_CMP(model.damping_ratio);
  GD_CMP(model.damping_law);
  GD_CMP(model.te_amplitude);
  GD_CMP(model.te_phase);
  GD_CMPS(model.friction.model);
  GD_CMP(model.friction.coefficient);
  GD_CMP(model.friction.oil_viscosity);
  GD_CMP(model.friction.roughness);
  GD_CMPS(stiffness_model);
  GD_CMPS(table_file);
  GD_CMP(table_n);
  for (size_t i = 0; i < a->table_n; i++) {
    GD_CMP(table_phase[i]);
    GD_CMP(table_k[i]);
  }
  GD_CMP(sweep.from_speed);
  GD_CMP(sweep.to_speed);
  GD_CMP(sweep.points);
  GD_CMP(sweep.up);
  GD_CMP(sweep.down);
  GD_CMP(sweep.jump_threshold);
  GD_CMP(sweep.peak_prominence);
  GD_CMP(sweep.steady.settle_cycles);
  GD_CMP(sweep.steady.record_cycles);
  GD_CMP(sweep.steady.samples_per_cycle);
  GD_CMPS(sweep.steady.ode.method);
  GD_CMP(sweep.steady.ode.rtol);
  GD_CMP(sweep.steady.ode.atol);
  GD_CMP(sweep.steady.ode.h_init);
  GD_CMP(sweep.steady.ode.h_max);
  GD_CMP(sweep.steady.ode.h_min);
  GD_CMP(sweep.steady.ode.event_tol);
  GD_CMP(sweep.steady.ode.max_steps);
  GD_CMP(sweep.steady.ode.pi_beta);
#undef GD_CMP
#undef GD_CMPS
  return NULL;
}

#endif /* GD_TEST_CONFIG_COMMON_H */

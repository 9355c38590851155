/* Input keys of the load-dependent mesh stiffness (mesh_stiffness.load_dependent,
 * mesh_stiffness.torque_grid_Nm; docs/input.md): defaults, values reaching the stiffness
 * parameters (N·m stay N·m: the torque grid is already SI), and the cross-key errors with
 * file, line and key in the message (DESIGN.md "Style").
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <string.h>

#include "geardyn/gd_config.h"

static void test_defaults_and_values(void **state) {
  (void)state;
  gd_config cfg;
  gd_error err = {0};
  assert_int_equal(gd_config_load_string("load: {torque_Nm: 500}\n", "d.yaml", NULL, NULL, 0,
                                         &cfg, &err),
                   GD_OK);
  gd_stiffness_params sp = gd_config_stiffness_params(&cfg);
  assert_int_equal(sp.load_dependent, 0);
  assert_int_equal(sp.n_torque_grid, 0);
  assert_null(sp.torque_grid);
  gd_config_free(&cfg);
  const char *yaml = "mesh_stiffness:\n  model: potential_energy\n  load_dependent: true\n"
                     "  torque_grid_Nm: [100, 250, 500, 1000, 2000]\n";
  assert_int_equal(gd_config_load_string(yaml, "c.yaml", NULL, NULL, 0, &cfg, &err), GD_OK);
  sp = gd_config_stiffness_params(&cfg);
  assert_int_equal(sp.load_dependent, 1);
  assert_int_equal(sp.n_torque_grid, 5);
  assert_true(sp.torque_grid[0] == 100.0 && sp.torque_grid[4] == 2000.0);
  gd_config_free(&cfg);
  /* with the per-pair contact model too (each pair its own force-deflection relation) */
  assert_int_equal(gd_config_load_string("mesh_stiffness: {model: potential_energy, "
                                         "load_dependent: true}\ncontact: {model: per_pair}\n",
                                         "p.yaml", NULL, NULL, 0, &cfg, &err),
                   GD_OK);
  sp = gd_config_stiffness_params(&cfg);
  assert_int_equal(sp.load_dependent, 1);
  assert_int_equal(cfg.model.contact_model, GD_CONTACT_MODEL_PER_PAIR);
  gd_config_free(&cfg);
}

static void expect_error(const char *yaml, const char *needle) {
  gd_config cfg;
  gd_error err = {0};
  assert_int_equal(gd_config_load_string(yaml, "e.yaml", NULL, NULL, 0, &cfg, &err), GD_EINPUT);
  if (strstr(err.message, needle) == NULL) {
    fail_msg("message '%s' lacks '%s'", err.message, needle);
  }
}

static void test_errors(void **state) {
  (void)state;
  expect_error("mesh_stiffness: {load_dependent: true}\n",
               "e.yaml:1: mesh_stiffness.load_dependent: true needs mesh_stiffness.model "
               "potential_energy");
  expect_error("mesh_stiffness: {load_dependent: yes}\n", "mesh_stiffness.load_dependent");
  expect_error("mesh_stiffness:\n  torque_grid_Nm: [500, 100]\n",
               "e.yaml:2: mesh_stiffness.torque_grid_Nm: value 2 = 100");
  expect_error("mesh_stiffness:\n  torque_grid_Nm: [-5]\n", "value 1 = -5");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults_and_values),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

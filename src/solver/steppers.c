/* Table of the available steppers, selected by name (like gsl_odeiv2_step_type).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "solver/ode_impl.h"

#include <string.h>

static const gd_ode_stepper_type *const gd_ode_steppers[] = {&gd_ode_stepper_dopri5,
                                                             &gd_ode_stepper_dop853};
/** The names above in their order (tests/unit/test_ode_order.c checks the two agree). */
#define GD_ODE_STEPPER_NAMES "dopri5, dop853"

const char *gd_ode_stepper_names(void) { return GD_ODE_STEPPER_NAMES; }

const gd_ode_stepper_type *gd_ode_stepper_find(const char *name) {
  if (name == NULL) {
    return &gd_ode_stepper_dopri5;
  }
  for (size_t i = 0; i < sizeof gd_ode_steppers / sizeof gd_ode_steppers[0]; ++i) {
    if (strcmp(gd_ode_steppers[i]->name, name) == 0) {
      return gd_ode_steppers[i];
    }
  }
  return NULL;
}

/* Private: steady-state runner shared by gd_steady_state(_root) and the sweep (which reuses one
 * integrator workspace for all its points). SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_STEADY_IMPL_H
#define GD_STEADY_IMPL_H

#include "geardyn/gd_analysis.h"

/* root: the tooth-root stress tracker of the model's pair and stiffness (created once by the
 * caller, borrowed); NULL leaves max_root_stress_* NaN. */
gd_status gd_steady_run(gd_model *m, gd_ode *ode, const gd_steady_params *sp,
                        const gd_root_track *root, double pinion_speed, double *y,
                        double *phase0, gd_sample_fn sample, void *sample_ctx, double *dte,
                        gd_point *out, gd_error *err);

/* Tracker for a model, or NULL if the pair's root sections cannot be computed (the steady
 * state then reports NaN root stresses instead of failing). Caller destroys it. */
gd_root_track *gd_steady_root_track(const gd_model *m);

/* The integrator settings of a steady-state run: sp->ode with an unlimited step count
 * (max_steps 0) replaced by GD_STEADY_MAX_STEPS_PER_SEGMENT, so that an absurd input (a
 * speed of 1e-300 rpm) ends with GD_EMAXSTEPS instead of running for ever. */
gd_ode_params gd_steady_ode_params(const gd_steady_params *sp);

#endif

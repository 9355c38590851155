/* Back-flank phasing of a pair: where on the mirror line of action each pinion tooth's back
 * flank is when its working flank is at a given mesh phase (docs/theory.md "Per-pair
 * contact"). Used by the per-pair mesh (back-flank stiffness of each pair) and by friction
 * on the back flank (contact positions) of both contact models.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>

#include "geometry/pair_impl.h"

/* Pinion tooth ν passes the pitch point on the working line at age a_P (the path from the
 * start of active profile to the pitch point, in base pitches) and, after turning by its
 * thickness on the operating pitch circle s_w1 / r_w1, on the back line at back age ε − a_P,
 * so b = a + δ with δ = ε − 2 a_P − s_w1 / p_w. s_w1 is the generated thickness minus half
 * of the backlash not already given by the centre distance (both gears thinned alike). */
double gd_pair_back_offset(const gd_pair *pair) {
  const gd_pair_geom *g = &pair->geom;
  const gd_pair_params *pp = &pair->params;
  const double aw = g->operating_pressure_angle;
  const double alpha = pp->pressure_angle;
  const double rb1 = g->gear[GD_PINION].base_radius;
  const double a_p = (rb1 * tan(aw) - g->sap_distance) / g->base_pitch;
  double sw[2]; /* generated (backlash-free) thicknesses on the operating pitch circles */
  for (int i = 0; i < 2; ++i) {
    const gd_gear_geom *gi = &g->gear[i];
    sw[i] = gd_pair_thickness_at(pp->module, alpha, pp->gear[i].profile_shift, gi->pitch_radius,
                                 gi->base_radius, gi->operating_pitch_radius);
  }
  const double pw =
      2.0 * GD_PI * g->gear[GD_PINION].operating_pitch_radius / (double)pp->gear[GD_PINION].teeth;
  const double j_geom = pw - sw[0] - sw[1]; /* circumferential, on the operating circle */
  const double j_t = pp->backlash / cos(aw);
  const double s1 = sw[0] - 0.5 * (j_t - j_geom);
  return g->contact_ratio - 2.0 * a_p - s1 / pw;
}

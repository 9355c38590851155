/* A tracked tooth pair over its engagement: its load from the load sharing of the whole mesh
 * (with tip relief and pitch errors, mesh_mods.c) and the root stress of both of its teeth
 * (the paper's Fig. 7, quasi-statically).
 *
 * The pair entering at mesh position c (pinion tooth c mod z1, gear tooth c mod z2) is, at
 * engagement position s ∈ [0, ε_α), the pair of age j = ⌊s⌋ at position (c + ⌊s⌋, s − ⌊s⌋)
 * of the mesh. Its contact lies at l1 = l_SAP1 + s p_b from T1, on the pinion at
 * r1 = √(r_b1² + l1²) (root → tip as s grows), on the gear at r2 = √(r_b2² + (T1T2 − l1)²)
 * (tip → root). Root stress of each tooth: ISO 6336-3 critical section (30° tangents) with
 * the bending lever of the actual load position and the stress correction Y_S there
 * (gd_root_section_stress): σ = F_j cos α_n/(b m) Y_F(r) Y_S(r), no Y_ε (F_j is the actual
 * load of the pair, not a share assumed by the standard).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>

#include "geardyn/gd_strength.h"
#include "geardyn/gd_tooth.h"
#include "stiffness/mesh_impl.h"

gd_status gd_mesh_track_pair(const gd_mesh *mesh, long cycle, const double *s, size_t n,
                             double force, gd_track_point *out, gd_error *err) {
  if (mesh == NULL || (n > 0 && (s == NULL || out == NULL))) {
    return gd_error_set(err, GD_EINVAL, "gd_mesh_track_pair: NULL argument");
  }
  gd_root_section sec[2];
  for (int g = 0; g < 2; ++g) {
    gd_status st = gd_root_section_compute(mesh->pair, g, &sec[g], err);
    if (st != GD_OK) {
      return st;
    }
  }
  const gd_pair_geom *geom = gd_pair_get_geom(mesh->pair);
  const double rb[2] = {geom->gear[GD_PINION].base_radius, geom->gear[GD_GEAR].base_radius};
  for (size_t i = 0; i < n; ++i) {
    gd_track_point *o = &out[i];
    const double si = s[i];
    if (!isfinite(si)) {
      return gd_error_set(err, GD_EINVAL, "gd_mesh_track_pair: position %zu is not finite", i);
    }
    const double l1 = mesh->l_sap1 + si * mesh->pb;
    o->position = si;
    o->roll_angle[GD_PINION] = l1 / rb[GD_PINION];
    o->roll_angle[GD_GEAR] = (mesh->t1t2 - l1) / rb[GD_GEAR];
    o->in_contact = si >= 0.0 && si < mesh->eps;
    o->load = 0.0;
    o->share = 0.0;
    for (int g = 0; g < 2; ++g) {
      o->radius[g] = NAN;
      o->root_stress[g] = 0.0;
    }
    if (!o->in_contact) {
      continue;
    }
    const double age = floor(si);
    const int j = (int)age;
    gd_mesh_state ms;
    gd_status st = gd_mesh_solve_at(mesh, cycle + (long)age, si - age, force, &ms, err);
    if (st != GD_OK) {
      return st;
    }
    if (j >= ms.n_pairs) { /* rounding at s just below ε_α */
      o->in_contact = 0;
      continue;
    }
    o->load = ms.load[j];
    o->share = ms.share[j];
    for (int g = 0; g < 2; ++g) {
      o->radius[g] = ms.radius[g][j];
      if (o->load > 0.0) {
        st = gd_root_section_stress(&sec[g], o->radius[g], o->load, &o->root_stress[g], err);
        if (st != GD_OK) {
          gd_error_prefix(err, "%s root stress at engagement position %.9g: ",
                          gd_gear_name(g), si);
          return st;
        }
      }
    }
  }
  return GD_OK;
}

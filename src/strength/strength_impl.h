/* geardyn — private helpers of src/strength/. Not part of the public API.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_STRENGTH_IMPL_H
#define GD_STRENGTH_IMPL_H

#include "geardyn/gd_strength.h"

/** Protuberance residual s_pr of the basic rack, m: 0 (no protuberance tool, the only
 *  case supported; ISO 6336-3:2006 eq. for E keeps the term so the formula reads as in
 *  the standard). */
#define GD_ROOT_PROTUBERANCE_RESIDUAL 0.0

/** mm per m, for error messages only. */
#define GD_STRENGTH_MM_PER_M 1e3

#endif /* GD_STRENGTH_IMPL_H */

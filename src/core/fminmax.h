/* fmax / fmin for hot loops: the C99 semantics (a NaN argument is ignored; both NaN give
 * NaN), inlined — GCC calls libm for fmax/fmin unless -ffinite-math-only, and the
 * recorders call them several times per step.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_CORE_FMINMAX_H
#define GD_CORE_FMINMAX_H

static inline double gd_fmax(double a, double b) { return (b > a || a != a) ? b : a; }
static inline double gd_fmin(double a, double b) { return (b < a || a != a) ? b : a; }

#endif /* GD_CORE_FMINMAX_H */

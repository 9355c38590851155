/* Sorting of phase lists (breakpoints, table nodes) shared by the numerical modules.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_CORE_SORT_H
#define GD_CORE_SORT_H

#include <stddef.h>

/** Sorts v[0..n) increasingly (qsort). */
void gd_sort_doubles(double *v, size_t n);
/** Sorts v[0..n) increasingly and drops repeated values in place; returns how many are
 *  left. */
size_t gd_sort_unique(double *v, size_t n);

#endif /* GD_CORE_SORT_H */

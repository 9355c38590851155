/* Sorting of phase lists. SPDX-License-Identifier: GPL-3.0-or-later */
#include "core/sort.h"

#include <stdlib.h>

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void gd_sort_doubles(double *v, size_t n) { qsort(v, n, sizeof *v, cmp_double); }

size_t gd_sort_unique(double *v, size_t n) {
  gd_sort_doubles(v, n);
  size_t m = 0;
  for (size_t i = 0; i < n; ++i) {
    if (m == 0 || v[i] > v[m - 1]) {
      v[m++] = v[i];
    }
  }
  return m;
}

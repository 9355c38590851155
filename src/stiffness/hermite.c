/* C1 piecewise-cubic Hermite interpolation with Bessel tangents (the tables of the
 * potential_energy model, model_potential_energy.c).
 *
 * Why C1 and not the piecewise-linear table of the "table" model: a linear table of a curved
 * k(p) has a kink at every node (256 per mesh cycle). The kinks are not solver breakpoints,
 * and an explicit Runge–Kutta step across one is rejected or shortened by the error control:
 * the Table-1 demo study took 137 (standard) and 187 (HCR) accepted steps per mesh cycle and
 * 15 % / 27 % rejected steps, against 90 / 93 and 4–5 % with this interpolant. Its derivative
 * is continuous, so the steps see the smooth function the tooth mechanics describes.
 *
 * Why Bessel tangents (the derivative at a node of the parabola through it and its two
 * neighbours; de Boor, A Practical Guide to Splines, 2001, ch. IV; Fritsch & Carlson 1980
 * call them three-point tangents) and not a global cubic spline or a monotone (Fritsch–
 * Carlson, Akima, Steffen) rule: the tangents are LINEAR and LOCAL in the node values. The
 * per-pair secant stiffnesses κ_j of the potential_energy model add up to the mesh stiffness
 * at every node (Σ_j κ(p_i + j) = k(p_i)); a linear rule on the same nodes keeps that sum
 * exact between the nodes too (Σ_j κ(p + j) = k(p) for every p), which the per-pair dynamic
 * model needs to reduce to the lumped one. Monotone rules are nonlinear in the values (the
 * sum would hold only at the nodes); k is smooth between its jumps, so overshoot is not an
 * issue. Accuracy O(h³) (h = 1/256 of a mesh cycle: 1e-9 relative midway between the nodes
 * for the Table-1 pair, against 1e-5 of the linear table; tests/unit/test_stiffness_pe.c).
 * No Debian library offers this for a list of runs split by jump segments with the
 * coefficients exposed for an inline evaluation in the ODE right-hand side (GSL's cspline is
 * global, its Akima and Steffen rules are nonlinear).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "stiffness/stiffness_impl.h"

/* The nodes of gd_hermite_build: n + 1 of them, node n being the end point (x_end, y_end)
 * of segment n − 1; values y[i·stride]. */
typedef struct {
  size_t n;
  const double *x, *y;
  double x_end, y_end;
  size_t stride;
} hermite_nodes;

static double node_x(const hermite_nodes *nd, size_t i) {
  return i < nd->n ? nd->x[i] : nd->x_end;
}
static double node_y(const hermite_nodes *nd, size_t i) {
  return i < nd->n ? nd->y[i * nd->stride] : nd->y_end;
}

/* The one tangent rule of both gd_hermite_build and gd_bessel_tangents: the tangent at node k
 * of the run of nodes a…b (a < b). A run of one segment: its secant. Otherwise the
 * derivative at k of the parabola through three consecutive nodes of the run, centred at k
 * (Bessel) or, at the run's ends, at its neighbour inside (one-sided three-point). In the
 * widths h_l, h_r and divided differences d_l, d_r of the two intervals of the parabola:
 *   left end   d_l − h_l (d_r − d_l)/(h_l + h_r)
 *   centre     (h_r d_l + h_l d_r)/(h_l + h_r)
 *   right end  d_r + h_r (d_r − d_l)/(h_l + h_r)
 * (the operation order of the two former copies of the rule, so the tables are unchanged to
 * the bit). */
static double run_tangent(const hermite_nodes *nd, size_t a, size_t b, size_t k) {
  if (b - a == 1) {
    return (node_y(nd, b) - node_y(nd, a)) / (node_x(nd, b) - node_x(nd, a));
  }
  const size_t c = k <= a ? a + 1 : (k >= b ? b - 1 : k); /* centre of the parabola */
  const double xc = node_x(nd, c), yc = node_y(nd, c);
  const double hl = xc - node_x(nd, c - 1), hr = node_x(nd, c + 1) - xc;
  const double dl = (yc - node_y(nd, c - 1)) / hl, dr = (node_y(nd, c + 1) - yc) / hr;
  if (k < c) {
    return dl - hl * (dr - dl) / (hl + hr);
  }
  if (k > c) {
    return dr + hr * (dr - dl) / (hl + hr);
  }
  return (hr * dl + hl * dr) / (hl + hr);
}

void gd_hermite_build(size_t n, const double *x, double x_end, const double *y, size_t y_stride,
                      double y_end, const unsigned char *linear, double *c, size_t c_stride) {
  const hermite_nodes nd = {n, x, y, x_end, y_end, y_stride};
  /* Runs: maximal sequences of segments that are not marked linear; node indices a…b. */
  size_t s = 0;
  while (s < n) {
    if (linear != NULL && linear[s]) {
      const double h = node_x(&nd, s + 1) - x[s];
      const double y0 = y[s * y_stride];
      double *cs = c + s * c_stride;
      cs[0] = y0;
      cs[1] = (node_y(&nd, s + 1) - y0) / h;
      cs[2] = 0.0;
      cs[3] = 0.0;
      ++s;
      continue;
    }
    const size_t a = s;
    size_t b = s + 1; /* last node of the run */
    while (b < n && !(linear != NULL && linear[b])) {
      ++b;
    }
    /* the segments a…b−1; the tangent at a segment's end is the next one's at its start */
    double m0 = run_tangent(&nd, a, b, a);
    for (size_t i = a; i < b; ++i) {
      const double x0 = node_x(&nd, i), x1 = node_x(&nd, i + 1);
      const double y0 = node_y(&nd, i), y1 = node_y(&nd, i + 1);
      const double h = x1 - x0, d = (y1 - y0) / h;
      const double m1 = run_tangent(&nd, a, b, i + 1);
      double *cs = c + i * c_stride;
      cs[0] = y0;
      cs[1] = m0;
      cs[2] = (3.0 * d - 2.0 * m0 - m1) / h;
      cs[3] = (m0 + m1 - 2.0 * d) / (h * h);
      m0 = m1;
    }
    s = b;
  }
}

void gd_bessel_tangents(size_t n, const double *x, const double *y, double *m) {
  /* one run over all n nodes: nodes 0…n−2 start segments, node n − 1 is the end node */
  const hermite_nodes nd = {n - 1, x, y, x[n - 1], y[n - 1], 1};
  for (size_t k = 0; k < n; ++k) {
    m[k] = run_tangent(&nd, 0, n - 1, k);
  }
}

double gd_cubic_integral(const double *c, double h) {
  return h * (c[0] + h * (c[1] / 2.0 + h * (c[2] / 3.0 + h * c[3] / 4.0)));
}

void gd_cubic_range(const double *c, double h, double *lo, double *hi) {
  /* ends and the interior stationary points: c1 + 2 c2 d + 3 c3 d² = 0 */
  double v[4] = {c[0], gd_cubic_eval(c, h), c[0], c[0]};
  size_t nv = 2;
  const double qa = 3.0 * c[3], qb = 2.0 * c[2], qc = c[1];
  if (qa != 0.0) {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double r = sqrt(disc);
      const double d1 = (-qb - r) / (2.0 * qa), d2 = (-qb + r) / (2.0 * qa);
      if (d1 > 0.0 && d1 < h) {
        v[nv++] = gd_cubic_eval(c, d1);
      }
      if (d2 > 0.0 && d2 < h) {
        v[nv++] = gd_cubic_eval(c, d2);
      }
    }
  } else if (qb != 0.0) {
    const double d1 = -qc / qb;
    if (d1 > 0.0 && d1 < h) {
      v[nv++] = gd_cubic_eval(c, d1);
    }
  }
  *lo = v[0];
  *hi = v[0];
  for (size_t i = 1; i < nv; ++i) {
    *lo = fmin(*lo, v[i]);
    *hi = fmax(*hi, v[i]);
  }
}

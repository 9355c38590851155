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

/* x and y of node i of the n + 1 nodes (node n is the end point of segment n − 1). */
static double node_x(size_t n, const double *x, double x_end, size_t i) {
  return i < n ? x[i] : x_end;
}
static double node_y(size_t n, const double *y, size_t stride, double y_end, size_t i) {
  return i < n ? y[i * stride] : y_end;
}

void gd_hermite_build(size_t n, const double *x, double x_end, const double *y, size_t y_stride,
                      double y_end, const unsigned char *linear, double *c, size_t c_stride) {
  /* Runs: maximal sequences of segments that are not marked linear; node indices a…b. */
  size_t s = 0;
  while (s < n) {
    if (linear != NULL && linear[s]) {
      const double h = node_x(n, x, x_end, s + 1) - x[s];
      const double y0 = y[s * y_stride];
      double *cs = c + s * c_stride;
      cs[0] = y0;
      cs[1] = (node_y(n, y, y_stride, y_end, s + 1) - y0) / h;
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
    /* tangents at the run's nodes a…b, then the segments a…b−1 */
    double m_prev = 0.0;
    for (size_t i = a; i < b; ++i) {
      const double x0 = node_x(n, x, x_end, i), x1 = node_x(n, x, x_end, i + 1);
      const double y0 = node_y(n, y, y_stride, y_end, i);
      const double y1 = node_y(n, y, y_stride, y_end, i + 1);
      const double h = x1 - x0, d = (y1 - y0) / h;
      double m0, m1;
      if (b - a == 1) { /* a run of one segment: the straight line */
        m0 = d;
        m1 = d;
      } else {
        if (i == a) { /* one-sided: the parabola through nodes a, a+1, a+2 at a */
          const double h1 = node_x(n, x, x_end, i + 2) - x1;
          const double d1 = (node_y(n, y, y_stride, y_end, i + 2) - y1) / h1;
          m0 = d - h * (d1 - d) / (h + h1);
        } else {
          m0 = m_prev;
        }
        if (i + 1 == b) { /* one-sided at b: the parabola through b−2, b−1, b */
          const double hm = x0 - node_x(n, x, x_end, i - 1);
          const double dm = (y0 - node_y(n, y, y_stride, y_end, i - 1)) / hm;
          m1 = d + h * (d - dm) / (hm + h);
        } else { /* Bessel: the parabola through i, i+1, i+2 at i+1 */
          const double h1 = node_x(n, x, x_end, i + 2) - x1;
          const double d1 = (node_y(n, y, y_stride, y_end, i + 2) - y1) / h1;
          m1 = (h1 * d + h * d1) / (h + h1);
        }
      }
      double *cs = c + i * c_stride;
      cs[0] = y0;
      cs[1] = m0;
      cs[2] = (3.0 * d - 2.0 * m0 - m1) / h;
      cs[3] = (m0 + m1 - 2.0 * d) / (h * h);
      m_prev = m1;
    }
    s = b;
  }
}

void gd_bessel_tangents(size_t n, const double *x, const double *y, double *m) {
  if (n == 2) {
    m[0] = m[1] = (y[1] - y[0]) / (x[1] - x[0]);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    if (i == 0) { /* the parabola through nodes 0, 1, 2 at 0 */
      const double h = x[1] - x[0], h1 = x[2] - x[1];
      const double d = (y[1] - y[0]) / h, d1 = (y[2] - y[1]) / h1;
      m[i] = d - h * (d1 - d) / (h + h1);
    } else if (i + 1 == n) { /* through n−3, n−2, n−1 at n−1 */
      const double hm = x[i - 1] - x[i - 2], h = x[i] - x[i - 1];
      const double dm = (y[i - 1] - y[i - 2]) / hm, d = (y[i] - y[i - 1]) / h;
      m[i] = d + h * (d - dm) / (hm + h);
    } else { /* Bessel: through i−1, i, i+1 at i */
      const double h = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
      const double d = (y[i] - y[i - 1]) / h, d1 = (y[i + 1] - y[i]) / h1;
      m[i] = (h1 * d + h * d1) / (h + h1);
    }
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

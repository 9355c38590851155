/* Test problems with closed-form solutions for the ODE solver tests, and the solver set-up
 * they share (create + initial state, failing the test on error).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef GD_TEST_ODE_PROBLEMS_H
#define GD_TEST_ODE_PROBLEMS_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "geardyn/gd_ode.h"

/* A solver for sys (params NULL = defaults) at the state (t0, y0); sys is copied. */
static inline gd_ode *ode_start(const gd_ode_system *sys, const gd_ode_params *params, double t0,
                                const double *y0) {
  gd_ode *ode = NULL;
  gd_error err;
  assert_int_equal(gd_ode_create(sys, params, &ode, &err), GD_OK);
  assert_int_equal(gd_ode_reset(ode, t0, y0), GD_OK);
  return ode;
}

/* Harmonic oscillator x'' = −ω² x: y = (x, v); with x(0) = 1, v(0) = 0:
 * x = cos ωt, v = −ω sin ωt. */
typedef struct {
  double omega; /* rad/s */
  unsigned long calls;
} osc_ctx;

static inline void osc_f(double omega, const double *y, double *f) {
  f[0] = y[1];
  f[1] = -omega * omega * y[0];
}

static inline int osc_rhs(double t, const double *y, double *f, void *ctx) {
  (void)t;
  osc_ctx *c = ctx;
  c->calls++;
  osc_f(c->omega, y, f);
  return 0;
}

/* ω = 1 rad/s, for systems whose ctx belongs to events or observers (ctx unused here). */
static inline int osc_unit_rhs(double t, const double *y, double *f, void *ctx) {
  (void)t;
  (void)ctx;
  osc_f(1.0, y, f);
  return 0;
}

/* x(0) = 1, v(0) = 0: the initial state of every oscillator run. */
static const double osc_y0[2] = {1.0, 0.0};

/* The oscillator with c->omega from (x, v) = osc_y0 at t = 0. */
static inline gd_ode *osc_start(osc_ctx *c, const gd_ode_params *params) {
  const gd_ode_system sys = {.dim = 2, .rhs = osc_rhs, .ctx = c};
  return ode_start(&sys, params, 0.0, osc_y0);
}

static inline void osc_exact(double omega, double t, double *y) {
  y[0] = cos(omega * t);
  y[1] = -omega * sin(omega * t);
}

/* y' = −y + sin t, y(0) = 1: y = 1.5 e^(−t) + (sin t − cos t)/2. */
static inline int lin_rhs(double t, const double *y, double *f, void *ctx) {
  (void)ctx;
  f[0] = -y[0] + sin(t);
  return 0;
}

static inline double lin_exact(double t) { return 1.5 * exp(-t) + 0.5 * (sin(t) - cos(t)); }

/* y' = −y + sin t from y(0) = 1 at t = 0. */
static inline gd_ode *lin_start(const gd_ode_params *params) {
  const gd_ode_system sys = {.dim = 1, .rhs = lin_rhs};
  const double y0 = 1.0;
  return ode_start(&sys, params, 0.0, &y0);
}

/* Least-squares slope of log(e) over log(h). */
static inline double loglog_slope(const double *h, const double *e, size_t n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = log(h[i]), y = log(e[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double dn = (double)n;
  return (dn * sxy - sx * sy) / (dn * sxx - sx * sx);
}

#endif

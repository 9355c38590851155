/* PI step-size control for embedded Runge–Kutta pairs.
 *
 * h_new = h · fac,  fac = safety · err^(−alpha) · err_old^(beta), clamped to [facmin, facmax],
 * alpha = 1/(q+1) − w·beta (q = order of the error estimate). K. Gustafsson, "Control
 * theoretic techniques for stepsize selection in explicit Runge–Kutta methods", ACM TOMS 17
 * (1991) 533–554; Hairer, Nørsett & Wanner, Solving ODEs I, §II.4 (eq. 4.13 and the PI
 * variant). The constants (beta, w, safety, facmin, facmax) are those of each method's
 * reference code and live with the stepper (gd_ode_stepper_type.control): DOPRI5 beta =
 * 0.04, w = 0.75 (alpha = 0.17), DOP853 beta = 0 (alpha = 1/8); gd_ode_params.pi_beta can
 * set another beta (0 = the I controller of SciPy's solve_ivp). After a rejected step the
 * step is not allowed to grow (Hairer: "no increase after a rejection"); on a rejection only
 * the current error is used.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "solver/ode_impl.h"

#include <math.h>

/** Floor of the remembered error, so that a tiny error does not blow up the PI term
 *  (DOPRI5 and DOP853: FACOLD = max(ERR, 1e-4)); also the initial value. */
#define GD_CONTROL_ERR_FLOOR 1.0e-4

void gd_ode_control_init(gd_ode_control *c, const gd_ode_stepper_type *type, double beta) {
  const gd_ode_control_consts *k = &type->control;
  c->beta = beta;
  c->alpha = 1.0 / (double)(type->error_order + 1) - k->beta_weight * beta;
  c->safety = k->safety;
  c->facmin = k->facmin;
  c->facmax = k->facmax;
  c->log_err_floor = log(GD_CONTROL_ERR_FLOOR);
  gd_ode_control_forget(c);
}

void gd_ode_control_forget(gd_ode_control *c) { c->log_err_old = c->log_err_floor; }

double gd_ode_control_accepted(gd_ode_control *c, double err, double h, bool after_reject) {
  /* fac = safety·err^(−alpha)·err_old^beta as one exp of logs (one log and one exp per step
   * instead of two pow). err = 0 (a polynomial solution) gives log = −inf, fac = +inf,
   * clamped to facmax below. */
  const double lerr = log(err);
  double fac = c->safety * exp(c->beta * c->log_err_old - c->alpha * lerr);
  if (!(fac <= c->facmax)) {
    fac = c->facmax;
  }
  if (fac < c->facmin) {
    fac = c->facmin;
  }
  if (after_reject && fac > 1.0) {
    fac = 1.0;
  }
  /* = fmax (lerr is finite or −inf here), without the libm call of every step */
  c->log_err_old = lerr > c->log_err_floor ? lerr : c->log_err_floor;
  return h * fac;
}

double gd_ode_control_rejected(const gd_ode_control *c, double err, double h) {
  double fac = c->safety * exp(-c->alpha * log(err));
  if (fac < c->facmin) {
    fac = c->facmin;
  }
  if (fac > 1.0) { /* cannot happen for err > 1; keeps a rejection from growing h */
    fac = 1.0;
  }
  return h * fac;
}

#!/usr/bin/python3
# geardyn benchmark peer: the lumped spur-pair model written the way a user would write it
# with SciPy (solve_ivp, RK45 = Dormand–Prince 5(4), or with --method DOP853 Hairer's
# Dormand–Prince 8(5,3)), independently of the C sources.
#
# Sources of every formula (nothing here is taken from geardyn's C code):
#   - DESIGN.md "Definitions" and the header comment of include/geardyn/gd_dynamics.h
#     (states, equations of motion, force law with backlash, damping, TE, sweep protocol);
#   - ISO 6336-1:2006 method B, clause 9 (q', c'th, C_M, C_R, C_B, c_gamma_alpha) and
#     eq. (30) (reduced mass), coefficients as listed in shared/notes/reference-values.md;
#   - docs/stiffness.md "Engagement ramps" for mesh_stiffness.ramp_fraction (each pair's
#     stiffness is a trapezoid over its contact interval, k_pair = c_gamma_alpha b/(eps - w));
#   - standard involute geometry (e.g. Niemann/Winter, Maschinenelemente II, ch. 21):
#     inv(alpha_w) = inv(alpha) + 2 tan(alpha) (x1 + x2)/(z1 + z2),
#     g_alpha = sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a_w sin(alpha_w).
#
# Usage:
#   /usr/bin/python3 bench/scipy_model.py constants [--json]
#   /usr/bin/python3 bench/scipy_model.py sweep --from-rpm 100 --to-rpm 9000 --points 20 \
#       --settle 50 --record 20 --csv out.csv --json out.json [--method DOP853]
# Call /usr/bin/python3 explicitly: the python3 first on PATH does not see Debian's SciPy.
# SPDX-License-Identifier: GPL-3.0-or-later

import argparse
import json
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# ISO 6336-1:2006 method B, table 9 (eq. 71): q' coefficients, q' in mm·µm/N.
ISO_C = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
ISO_CM = 0.8          # C_M, theoretical-to-measured correction (ISO 6336-1 9.3.2)
ISO_CR = 1.0          # C_R, solid gear blanks (ISO 6336-1 9.3.3)
ISO_E_REF = 206.0e9   # Pa, reference Young's modulus of the c' formula (E/206 GPa)
ISO_ALPHA_REF_DEG = 20.0  # deg, reference rack pressure angle of C_B
ISO_HFP_REF = 1.2     # h_fP/m_n reference of C_B
ISO_SMALL_EPS = 1.2   # below this eps_alpha c_gamma_alpha gets the factor 0.9
ISO_SMALL_EPS_FACTOR = 0.9
N_PER_MM_UM = 1.0e9   # 1 N/(mm·µm) = 1e9 N/m²

# Contact modes (the branch of the force law), as in gd_dynamics.h.
FLANK, LOSS, BACK = 0, 1, 2
# A call that ends farther than this fraction of j_n outside its mode's branch has missed an
# event (rounding at a root stays far below: x ~ 1e-5 m, rtol 1e-8).
MODE_TOL_REL = 1.0e-6

# The paper's Table-1 pair (DESIGN.md "Input file" defaults), SI.
DEFAULT_CASE = {
    "z1": 49, "z2": 51,
    "module": 4.0e-3,            # m
    "face_width": 15.0e-3,       # m
    "pressure_angle": math.radians(20.0),
    "x1": 0.0, "x2": 0.0,
    "ha": 1.0, "hf": 1.25, "rho_f": 0.38,   # basic rack in module units, both gears
    "bore1": 40.0e-3, "bore2": 40.0e-3,      # m
    "E": 206.0e9, "nu": 0.3, "rho": 7850.0,  # Pa, -, kg/m³
    "backlash": 0.10e-3,          # m, normal backlash j_n along the line of action
    "torque": 500.0,              # N·m on the pinion
    "ramp": 0.1,                  # mesh_stiffness.ramp_fraction (geardyn's default; 0 = square wave)
    "zeta": 0.05,                 # damping ratio, proportional law
    "damping_law": "proportional",
    "te_amplitude": 2.0e-6,       # m
    "te_phase": 0.0,              # rad
    "rtol": 1.0e-8, "atol": 1.0e-12,
}


def involute(a):
    return math.tan(a) - a


def inv_involute(v):
    """Solves tan(a) - a = v for a in (0, pi/2) by Newton from a cube-root start."""
    a = (3.0 * v) ** (1.0 / 3.0) if v > 0 else 0.0
    a = max(a, 1e-6)
    for _ in range(60):
        f = involute(a) - v
        da = f / (math.tan(a) ** 2)      # d(inv)/da = tan²a
        a -= da
        if abs(da) < 1e-15 * max(1.0, a):
            break
    return a


class Pair:
    """Geometry, ISO 6336 stiffness, inertias and the derived model constants."""

    def __init__(self, case):
        c = dict(case)
        self.case = c
        m, al = c["module"], c["pressure_angle"]
        z1, z2 = c["z1"], c["z2"]
        x1, x2 = c["x1"], c["x2"]
        self.r1, self.r2 = m * z1 / 2.0, m * z2 / 2.0
        self.rb1, self.rb2 = self.r1 * math.cos(al), self.r2 * math.cos(al)
        self.ra1 = self.r1 + m * (c["ha"] + x1)
        self.ra2 = self.r2 + m * (c["ha"] + x2)
        self.rf1 = self.r1 - m * (c["hf"] - x1)
        self.rf2 = self.r2 - m * (c["hf"] - x2)
        self.alpha_w = inv_involute(involute(al) + 2.0 * math.tan(al) * (x1 + x2) / (z1 + z2))
        self.a_w = (self.rb1 + self.rb2) / math.cos(self.alpha_w)
        self.p_b = math.pi * m * math.cos(al)
        self.g_alpha = (math.sqrt(self.ra1 ** 2 - self.rb1 ** 2)
                        + math.sqrt(self.ra2 ** 2 - self.rb2 ** 2)
                        - self.a_w * math.sin(self.alpha_w))
        self.eps = self.g_alpha / self.p_b

        # ISO 6336-1 method B, spur (beta = 0, z_n = z).
        C = ISO_C
        q = (C[0] + C[1] / z1 + C[2] / z2 + C[3] * x1 + C[4] * x1 / z1 + C[5] * x2
             + C[6] * x2 / z2 + C[7] * x1 ** 2 + C[8] * x2 ** 2)       # mm·µm/N
        self.q_prime = q
        self.c_th = 1.0 / q                                              # N/(mm·µm)
        self.c_B = ((1.0 + 0.5 * (ISO_HFP_REF - c["hf"]))
                    * (1.0 - 0.02 * (ISO_ALPHA_REF_DEG - math.degrees(al))))
        self.c_single = self.c_th * ISO_CM * ISO_CR * self.c_B * (c["E"] / ISO_E_REF)
        cga = self.c_single * (0.75 * self.eps + 0.25)
        if self.eps < ISO_SMALL_EPS:
            cga *= ISO_SMALL_EPS_FACTOR
        self.c_gamma_alpha = cga                                         # N/(mm·µm)
        b = c["face_width"]
        self.k_mean = cga * N_PER_MM_UM * b                              # N/m
        # iso6336 periodic model: every pair in contact adds k_pair over its contact
        # interval s in [0, eps) (s in mesh cycles since it entered at p = 0), rising
        # linearly over [0, w] and falling over [eps - w, eps) (w = ramp fraction, 0 = the
        # square wave n(p) k_pair); the trapezoid's area k_pair (eps - w) keeps the mean.
        self.ramp = float(c["ramp"])
        self.k_pair = self.k_mean / (self.eps - self.ramp)               # N/m per pair
        self.n_lo = int(math.floor(self.eps))
        self.eps_frac = self.eps - self.n_lo
        bp = {0.0, self.eps_frac % 1.0, self.ramp % 1.0, (self.eps - self.ramp) % 1.0}
        self.bp_unit = sorted(bp)   # breakpoints (jumps or kinks of k) in [0, 1)

        # Default inertias: solid discs between bore and dm = (da + df)/2.
        def disc(ra, rf, bore):
            dm = ra + rf  # (da + df)/2 = ra + rf
            return c["rho"] * b * math.pi / 32.0 * (dm ** 4 - bore ** 4)
        self.J1 = c.get("J1") or disc(self.ra1, self.rf1, c["bore1"])
        self.J2 = c.get("J2") or disc(self.ra2, self.rf2, c["bore2"])
        self.m_e = 1.0 / (self.rb1 ** 2 / self.J1 + self.rb2 ** 2 / self.J2)
        self.F_s = c["torque"] / self.rb1
        self.f_n = math.sqrt(self.k_mean / self.m_e) / (2.0 * math.pi)
        self.main_resonance_rpm = 60.0 * self.f_n / z1
        # ISO 6336-1 eq. (30) reduced mass per face width and resonance speed n_E1 (cross-check)
        def m_iso(ra, rf, rb, bore):
            dm = ra + rf
            qb = bore / dm
            return math.pi / 8.0 * c["rho"] * dm ** 4 / (2 * rb) ** 2 * (1.0 - qb ** 4)  # kg/m
        m1, m2 = m_iso(self.ra1, self.rf1, self.rb1, c["bore1"]), m_iso(self.ra2, self.rf2, self.rb2, c["bore2"])
        self.m_red = m1 * m2 / (m1 + m2)   # kg/m
        # ISO units: c_gamma_alpha in N/(mm·µm), m_red in kg/mm -> n_E1 in min^-1
        self.n_E1 = 30000.0 / (math.pi * z1) * math.sqrt(cga / (self.m_red * 1e-3))

    def pairs(self, p):
        """n(p): floor(eps)+1 pairs for p mod 1 in [0, frac(eps)), floor(eps) otherwise."""
        return self.n_lo + 1 if (p % 1.0) < self.eps_frac else self.n_lo

    def stiffness(self, p):
        """k(p), N/m: sum of the trapezoids of the pairs in contact at phase p."""
        u = p % 1.0
        k = 0.0
        w = self.ramp
        for j in range(self.n_lo + 2):
            s = u + j                 # cycles since this pair entered
            if s >= self.eps:
                break
            if w > 0.0:
                k += self.k_pair * min(1.0, s / w, (self.eps - s) / w)
            else:
                k += self.k_pair
        return k

    def breakpoints(self, p_from, p_to):
        """Phases in (p_from, p_to) where k(p) jumps or has a kink, sorted."""
        out = []
        k = math.floor(p_from)
        while k <= p_to:
            for b in self.bp_unit:
                if p_from < k + b < p_to:
                    out.append(k + b)
            k += 1
        return sorted(out)

    def constants(self):
        return {
            "contact_ratio": self.eps,
            "operating_pressure_angle_deg": math.degrees(self.alpha_w),
            "center_distance_mm": self.a_w * 1e3,
            "base_pitch_mm": self.p_b * 1e3,
            "path_of_contact_mm": self.g_alpha * 1e3,
            "base_radius_mm": [self.rb1 * 1e3, self.rb2 * 1e3],
            "q_prime_mm_um_per_N": self.q_prime,
            "c_th_N_per_mm_um": self.c_th,
            "C_B": self.c_B,
            "c_prime_N_per_mm_um": self.c_single,
            "c_gamma_alpha_N_per_mm_um": self.c_gamma_alpha,
            "mean_stiffness_N_per_m": self.k_mean,
            "ramp_fraction": self.ramp,
            "pair_stiffness_N_per_m": self.k_pair,
            "inertia_kgm2": [self.J1, self.J2],
            "equivalent_mass_kg": self.m_e,
            "static_force_N": self.F_s,
            "natural_frequency_Hz": self.f_n,
            "main_resonance_rpm": self.main_resonance_rpm,
            "iso_reduced_mass_kg_per_mm": self.m_red * 1e-3,
            "iso_resonance_speed_rpm": self.n_E1,
        }


class Model:
    """The 4-state model of gd_dynamics.h, integrated with solve_ivp (RK45 or DOP853)."""

    def __init__(self, pair, rtol, atol, samples_per_cycle=64, reuse_step=True,
                 method="RK45"):
        self.g = pair
        c = pair.case
        self.T1 = c["torque"]
        self.jn = c["backlash"]
        self.A = c["te_amplitude"]
        self.psi = c["te_phase"]
        self.zeta = c["zeta"]
        self.law = c["damping_law"]
        self.rtol, self.atol = rtol, atol
        self.spc = samples_per_cycle
        self.reuse_step = reuse_step
        self.method = method
        self.rhs_calls = 0
        self.steps = 0
        self.events = 0
        self.ivp_calls = 0
        self.retries = 0
        self.h_last = None
        # c(p) = 2 zeta k(p) sqrt(m_e/k_mean) (proportional) or 2 zeta sqrt(k_mean m_e)
        self.cfac = 2.0 * self.zeta * math.sqrt(pair.m_e / pair.k_mean)
        self.c_const = 2.0 * self.zeta * math.sqrt(pair.k_mean * pair.m_e)

    # --- per-call closures: k, c and mode are constant within one solve_ivp call ---------
    def _make(self, k, mode, fm, p0):
        """k = (k_a, k_b): k(t) = k_a + k_b t within the current segment."""
        g = self.g
        rb1, rb2, J1, J2 = g.rb1, g.rb2, g.J1, g.J2
        T1, T2 = self.T1, self.T1 * rb2 / rb1
        A, psi, jn = self.A, self.psi, self.jn
        ka, kb = k
        prop = self.law == "proportional"
        cfac, cc = self.cfac, self.c_const
        w = 2.0 * math.pi * fm
        ph0 = 2.0 * math.pi * p0 + psi
        sin, cos = math.sin, math.cos
        model = self
        off = 0.0 if mode == FLANK else jn

        if mode == LOSS:
            def rhs(t, y):
                model.rhs_calls += 1
                return [y[2], y[3], T1 / J1, T2 / J2]
        elif prop:
            def rhs(t, y):
                model.rhs_calls += 1
                a = ph0 + w * t
                kt = ka + kb * t
                x = rb1 * y[0] + rb2 * y[1] + A * sin(a) + off
                xd = rb1 * y[2] + rb2 * y[3] + A * w * cos(a)
                F = kt * (x + cfac * xd)
                return [y[2], y[3], (T1 - rb1 * F) / J1, (T2 - rb2 * F) / J2]
        else:
            def rhs(t, y):
                model.rhs_calls += 1
                a = ph0 + w * t
                x = rb1 * y[0] + rb2 * y[1] + A * sin(a) + off
                xd = rb1 * y[2] + rb2 * y[3] + A * w * cos(a)
                F = (ka + kb * t) * x + cc * xd
                return [y[2], y[3], (T1 - rb1 * F) / J1, (T2 - rb2 * F) / J2]

        def gx(t, y):         # x
            return rb1 * y[0] + rb2 * y[1] + A * sin(ph0 + w * t)

        def gb(t, y):         # x + j_n
            return rb1 * y[0] + rb2 * y[1] + A * sin(ph0 + w * t) + jn

        evs = []
        if mode == FLANK:
            gx.terminal, gx.direction = True, -1.0
            evs = [(gx, LOSS)]
        elif mode == LOSS:
            gx.terminal, gx.direction = True, 1.0
            gb.terminal, gb.direction = True, -1.0
            evs = [(gx, FLANK), (gb, BACK)]
        else:
            gb.terminal, gb.direction = True, 1.0
            evs = [(gb, LOSS)]
        return rhs, evs

    def observe(self, t, Y, k, mode, fm, p0):
        """Force, DTE and mode for states Y (4 x n) at times t (n,) (vectorised)."""
        g = self.g
        a = 2.0 * math.pi * (p0 + fm * t) + self.psi
        dte = g.rb1 * Y[0] + g.rb2 * Y[1]
        x = dte + self.A * np.sin(a)
        xd = g.rb1 * Y[2] + g.rb2 * Y[3] + self.A * 2.0 * math.pi * fm * np.cos(a)
        kt = k[0] + k[1] * t
        cd = self.cfac * kt if self.law == "proportional" else self.c_const
        if mode == FLANK:
            F = kt * x + cd * xd
        elif mode == LOSS:
            F = np.zeros_like(x)
        else:
            F = kt * (x + self.jn) + cd * xd
        return F, dte

    def mode_of(self, t, y, fm, p0):
        x = (self.g.rb1 * y[0] + self.g.rb2 * y[1]
             + self.A * math.sin(2.0 * math.pi * (p0 + fm * t) + self.psi))
        if x > 0.0:
            return FLANK
        if x >= -self.jn:
            return LOSS
        return BACK

    def off_mode(self, t, y, mode, fm, p0):
        """The state is clearly (by more than 1e-6 j_n) outside the branch of `mode`."""
        x = (self.g.rb1 * y[0] + self.g.rb2 * y[1]
             + self.A * math.sin(2.0 * math.pi * (p0 + fm * t) + self.psi))
        tol = MODE_TOL_REL * self.jn
        if mode == FLANK:
            return x < -tol
        if mode == LOSS:
            return x > tol or x < -self.jn - tol
        return x > -self.jn + tol

    def static_state(self, p0=0.0):
        e0 = self.A * math.sin(2.0 * math.pi * p0 + self.psi)
        return np.array([(self.g.F_s / self.g.k_mean - e0) / self.g.rb1, 0.0, 0.0, 0.0])

    def steady(self, rpm, y, p0, mode, settle, record):
        """One speed point from state y, phase p0 and contact mode; returns the point's
        results, the final state, final phase and final mode."""
        g = self.g
        omega = rpm * 2.0 * math.pi / 60.0
        fm = omega * g.case["z1"] / (2.0 * math.pi)
        p_rec, p_end = p0 + settle, p0 + settle + record
        t_rec, t_end = settle / fm, (settle + record) / fm
        # stops: every stiffness breakpoint and the start of the record
        stops = [(b - p0) / fm for b in g.breakpoints(p0, p_end)]
        stops = sorted(set(stops + ([t_rec] if settle > 0 else []) + [t_end]))
        n_samp = record * self.spc
        ts_all = t_rec + np.arange(n_samp) / (self.spc * fm)
        samp_i = 0
        Fmax, Fmin = -math.inf, math.inf
        dmax, dmin = -math.inf, math.inf
        n_loss = n_back = 0
        t = 0.0
        y = np.asarray(y, dtype=float)
        steps0 = self.steps
        for ts in stops:
            tmid = 0.5 * (t + ts)
            # k is linear in t between breakpoints: fit it from two interior points
            t1, t2 = t + (ts - t) / 3.0, t + 2.0 * (ts - t) / 3.0
            k1, k2 = g.stiffness(p0 + fm * t1), g.stiffness(p0 + fm * t2)
            kb = (k2 - k1) / (t2 - t1)
            k = (k1 - kb * t1, kb)
            recording = t >= t_rec * (1.0 - 1e-14) and settle >= 0 and tmid > t_rec
            max_step = math.inf
            while t < ts:
                rhs, evs = self._make(k, mode, fm, p0)
                kw = {}
                if self.reuse_step and self.h_last is not None:
                    kw["first_step"] = min(self.h_last, ts - t, max_step)
                sol = solve_ivp(rhs, (t, ts), y, method=self.method, rtol=self.rtol,
                                atol=self.atol, events=[e for e, _ in evs],
                                dense_output=recording, max_step=max_step, **kw)
                self.ivp_calls += 1
                if sol.status < 0:
                    raise RuntimeError("solve_ivp failed at %g rpm, t = %g: %s"
                                       % (rpm, t, sol.message))
                nst = len(sol.t) - 1
                self.steps += nst
                if sol.status == 0 and nst >= 1 and self.off_mode(sol.t[-1], sol.y[:, -1],
                                                                  mode, fm, p0):
                    # solve_ivp sees an event only as a sign change between step ends: x
                    # crossing 0 and back within one step (a short contact re-entry, more
                    # likely with DOP853's long steps) is missed and the call ends in the
                    # wrong mode (for ever: the gears fly apart). Redo the call with a step
                    # bound, as a careful user would (counted in missed_event_retries).
                    self.retries += 1
                    max_step = float(np.diff(sol.t).max()) / 4.0
                    if max_step <= 1e-12 * (ts - t):
                        raise RuntimeError("mode inconsistent at %g rpm, t = %g" % (rpm, t))
                    continue
                if nst >= 1:
                    # the last step may be cut by an event or t_bound: use the one before
                    hs = np.diff(sol.t)
                    self.h_last = hs[-2] if nst >= 2 else hs[-1]
                t_new = sol.t[-1]
                y_new = sol.y[:, -1]
                if recording:
                    F, d = self.observe(sol.t, sol.y, k, mode, fm, p0)
                    j = samp_i
                    while j < n_samp and ts_all[j] < t_new:
                        j += 1
                    if j > samp_i:
                        tsamp = ts_all[samp_i:j]
                        Ys = sol.sol(tsamp)
                        Fs_, ds = self.observe(tsamp, Ys, k, mode, fm, p0)
                        F = np.concatenate((F, Fs_))
                        d = np.concatenate((d, ds))
                        if mode == LOSS:
                            n_loss += j - samp_i
                        elif mode == BACK:
                            n_back += j - samp_i
                        samp_i = j
                    Fmax, Fmin = max(Fmax, F.max()), min(Fmin, F.min())
                    dmax, dmin = max(dmax, d.max()), min(dmin, d.min())
                y = y_new
                if sol.status == 1:        # a terminal event: switch the force law
                    fired = [i for i, te in enumerate(sol.t_events) if len(te)]
                    mode = evs[fired[0]][1]
                    self.events += 1
                    t = t_new
                else:
                    t = ts
        point = {
            "speed_rpm": rpm,
            "mesh_frequency_Hz": fm,
            "dynamic_factor": Fmax / g.F_s,
            "max_mesh_force_N": Fmax,
            "min_mesh_force_N": Fmin,
            "dte_pp_um": (dmax - dmin) * 1e6,
            "contact_loss_fraction": n_loss / n_samp,
            "back_contact_fraction": n_back / n_samp,
            "steps": self.steps - steps0,
        }
        return point, y, p_end, mode

    def sweep(self, from_rpm, to_rpm, points, settle, record, directions=("up", "down"),
              progress=None):
        speeds = np.linspace(from_rpm, to_rpm, points)
        res = []
        y = self.static_state(0.0)
        p = 0.0
        mode = self.mode_of(0.0, y, 1.0, p)
        for d in directions:
            seq = speeds if d == "up" else speeds[::-1]
            if d == "down" and "up" not in directions:
                y, p = self.static_state(0.0), 0.0
                mode = self.mode_of(0.0, y, 1.0, p)
            for rpm in seq:
                pt, y, p, mode = self.steady(float(rpm), y, p, mode, settle, record)
                pt["direction"] = d
                res.append(pt)
                if progress:
                    progress(pt)
        return res


def time_rhs(pair, n=200000):
    """Cost of one bare right-hand side call (flank mode), ns."""
    m = Model(pair, 1e-8, 1e-12)
    rhs, _ = m._make((pair.k_mean, 0.0), FLANK, 1000.0, 0.0)
    y = m.static_state()
    t0 = time.perf_counter()
    for i in range(n):
        rhs(1e-6 * i, y)
    return (time.perf_counter() - t0) / n * 1e9


COLUMNS = ["speed_rpm", "direction", "mesh_frequency_Hz", "dynamic_factor",
           "max_mesh_force_N", "min_mesh_force_N", "dte_pp_um", "contact_loss_fraction",
           "back_contact_fraction"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    a_c = sub.add_parser("constants", help="derived constants of the pair")
    a_c.add_argument("--json", action="store_true")
    a_s = sub.add_parser("sweep", help="speed sweep up and down")
    a_s.add_argument("--from-rpm", type=float, default=100.0)
    a_s.add_argument("--to-rpm", type=float, default=9000.0)
    a_s.add_argument("--points", type=int, default=20)
    a_s.add_argument("--settle", type=int, default=50)
    a_s.add_argument("--record", type=int, default=20)
    a_s.add_argument("--samples", type=int, default=64, help="samples per mesh cycle")
    a_s.add_argument("--directions", default="up,down")
    a_s.add_argument("--rtol", type=float, default=DEFAULT_CASE["rtol"])
    a_s.add_argument("--atol", type=float, default=DEFAULT_CASE["atol"])
    a_s.add_argument("--method", choices=("RK45", "DOP853"), default="RK45",
                     help="solve_ivp method (RK45 = Dormand-Prince 5(4), DOP853 = 8(5,3))")
    a_s.add_argument("--no-reuse-step", action="store_true",
                     help="let solve_ivp pick the first step after every restart")
    a_s.add_argument("--csv", help="write the sweep table here")
    a_s.add_argument("--json", help="write timing and counts here")
    a_s.add_argument("--quiet", action="store_true")
    for a in (a_c, a_s):
        a.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a case value (SI units, keys of DEFAULT_CASE)")
    args = ap.parse_args(argv)

    case = dict(DEFAULT_CASE)
    for kv in args.set:
        key, val = kv.split("=", 1)
        if key not in case and key not in ("J1", "J2"):
            ap.error("unknown case key %r (known: %s)" % (key, ", ".join(case)))
        case[key] = type(case.get(key, 0.0))(val) if not isinstance(case.get(key), str) else val
    pair = Pair(case)

    if args.cmd == "constants":
        c = pair.constants()
        if args.json:
            json.dump(c, sys.stdout, indent=2)
            print()
        else:
            for k, v in c.items():
                print("%-32s %s" % (k, v))
        return 0

    model = Model(pair, args.rtol, args.atol, args.samples, not args.no_reuse_step,
                  args.method)
    dirs = tuple(args.directions.split(","))
    prog = None
    if not args.quiet:
        def prog(pt):
            print("%-4s %8.1f rpm  Kv %.6f  loss %.3f  steps %d"
                  % (pt["direction"], pt["speed_rpm"], pt["dynamic_factor"],
                     pt["contact_loss_fraction"], pt["steps"]), file=sys.stderr)
    t0 = time.perf_counter()
    res = model.sweep(args.from_rpm, args.to_rpm, args.points, args.settle, args.record,
                      dirs, prog)
    wall = time.perf_counter() - t0
    cycles = len(res) * (args.settle + args.record)
    summary = {
        "wall_time_s": wall,
        "method": args.method,
        "rtol": args.rtol,
        "atol": args.atol,
        "settle_cycles": args.settle,
        "record_cycles": args.record,
        "samples_per_cycle": args.samples,
        "points": len(res),
        "mesh_cycles": cycles,
        "steps": model.steps,
        "rhs_evals": model.rhs_calls,
        "events": model.events,
        "solve_ivp_calls": model.ivp_calls,
        "missed_event_retries": model.retries,
        "steps_per_mesh_cycle": model.steps / cycles,
        "ns_per_rhs_eval_total": wall / model.rhs_calls * 1e9,
        "ns_per_bare_rhs_call": time_rhs(pair),
        "constants": pair.constants(),
    }
    if args.csv:
        with open(args.csv, "w") as f:
            f.write(",".join(COLUMNS) + "\n")
            for pt in res:
                f.write(",".join(pt[c] if isinstance(pt[c], str) else repr(float(pt[c]))
                                 for c in COLUMNS) + "\n")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
    if not args.quiet:
        print(json.dumps({k: v for k, v in summary.items() if k != "constants"}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

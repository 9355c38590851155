#!/usr/bin/python3
# geardyn benchmark: compares a geardyn sweep (sweep.csv, summary.json) with the SciPy peer's
# sweep (bench/scipy_model.py --csv/--json) point by point and prints the table of figures.
# Exit status 1 if K_v differs by more than --kv-tol (relative) at any point, 2 on bad input.
# SPDX-License-Identifier: GPL-3.0-or-later

import argparse
import csv
import json
import math
import sys


def read_sweep(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for r in rows:
        key = (r["direction"].strip(), round(float(r["speed_rpm"]), 6))
        out[key] = r
    return out


def find_key(obj, name):
    """First value stored under `name` anywhere in a JSON object (summary layouts vary)."""
    if isinstance(obj, dict):
        if name in obj and isinstance(obj[name], (int, float)):
            return obj[name]
        for v in obj.values():
            r = find_key(v, name)
            if r is not None:
                return r
    elif isinstance(obj, list):
        for v in obj:
            r = find_key(v, name)
            if r is not None:
                return r
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scipy-csv", required=True)
    ap.add_argument("--scipy-json", required=True)
    ap.add_argument("--geardyn-csv", required=True)
    ap.add_argument("--geardyn-json", required=True)
    ap.add_argument("--geardyn-seconds", type=float, required=True)
    ap.add_argument("--geardyn-compute-seconds", type=float,
                    help="compute time to compare (default: run_time_s of the summary)")
    ap.add_argument("--kv-tol", type=float, default=0.01)
    ap.add_argument("--table", help="also write the point table (CSV) here")
    a = ap.parse_args()

    sp = read_sweep(a.scipy_csv)
    gd = read_sweep(a.geardyn_csv)
    with open(a.scipy_json) as f:
        sj = json.load(f)
    with open(a.geardyn_json) as f:
        gj = json.load(f)
    missing = sorted(set(sp) - set(gd))
    if missing:
        print("compare: geardyn has no point for %s" % (missing[:5],), file=sys.stderr)
        return 2

    print("Point by point (K_v = max F / F_s over the recorded cycles; loss = contact-loss "
          "fraction)")
    print("%-5s %9s %12s %12s %10s %8s %8s" % ("dir", "rpm", "Kv scipy", "Kv geardyn",
                                                 "rel diff", "loss sp", "loss gd"))
    worst = (0.0, None)
    rows = []
    order = [k for k in sp]  # scipy order = sweep order (up increasing, down decreasing)
    for key in order:
        s, g = sp[key], gd[key]
        ks, kg = float(s["dynamic_factor"]), float(g["dynamic_factor"])
        rel = abs(kg - ks) / abs(ks)
        ls, lg = float(s["contact_loss_fraction"]), float(g["contact_loss_fraction"])
        flag = "  <-- > %.0f %%" % (100 * a.kv_tol) if rel > a.kv_tol else ""
        print("%-5s %9.1f %12.6f %12.6f %9.2e %8.3f %8.3f%s"
              % (key[0], key[1], ks, kg, rel, ls, lg, flag))
        rows.append((key[0], key[1], ks, kg, rel, ls, lg))
        if rel > worst[0]:
            worst = (rel, key)
    if a.table:
        with open(a.table, "w") as f:
            f.write("direction,speed_rpm,kv_scipy,kv_geardyn,rel_diff,loss_scipy,loss_geardyn\n")
            for r in rows:
                f.write("%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n" % r)

    t_sp = sj["wall_time_s"]
    t_gd = a.geardyn_seconds
    cycles = sj["mesh_cycles"]
    gd_steps = find_key(gj, "steps")
    gd_rhs = find_key(gj, "rhs_evals")
    t_gd_run = a.geardyn_compute_seconds or find_key(gj, "run_time_s")
    print()
    print("Same sweep, same tolerance (rtol %s, atol %s): %d points, %d mesh cycles"
          % (sj.get("rtol", "1e-8"), sj.get("atol", "1e-12"), sj["points"], cycles))
    sp_label = "SciPy " + sj.get("method", "RK45")
    gd_label = "geardyn " + gj.get("inputs", {}).get("solver", {}).get("method", "dopri5")
    print("%-34s %16s %16s" % ("", sp_label, gd_label))
    print("%-34s %16.3f %16.3f" % ("wall time, s", t_sp, t_gd))
    if t_gd_run:
        print("%-34s %16.3f %16.3f" % ("compute time, s (sweep loop)", t_sp, t_gd_run))
    print("%-34s %16d %16s" % ("accepted steps", sj["steps"],
                               "%d" % gd_steps if gd_steps is not None else "n/a"))
    print("%-34s %16.1f %16s" % ("steps per mesh cycle", sj["steps_per_mesh_cycle"],
                                 "%.1f" % (gd_steps / cycles) if gd_steps else "n/a"))
    print("%-34s %16d %16s" % ("rhs evaluations", sj["rhs_evals"],
                               "%d" % gd_rhs if gd_rhs is not None else "n/a"))
    print("%-34s %16.0f %16s" % ("ns per rhs eval (wall / evals)", sj["ns_per_rhs_eval_total"],
                                 "%.0f" % (t_gd / gd_rhs * 1e9) if gd_rhs else "n/a"))
    if gd_rhs and t_gd_run:
        print("%-34s %16.0f %16.0f" % ("ns per rhs eval (compute / evals)",
                                       sj["ns_per_rhs_eval_total"], t_gd_run / gd_rhs * 1e9))
    if not gd_rhs and gd_steps:
        # dopri5 with FSAL: 6 evaluations per accepted step (plus rejected ones)
        print("%-34s %16s %16.0f" % ("ns per step (wall / steps)", "%.0f" % (t_sp / sj["steps"] * 1e9),
                                     t_gd / gd_steps * 1e9))
    print("%-34s %16.0f %16s" % ("ns per bare python rhs call", sj["ns_per_bare_rhs_call"], ""))
    ratio = t_sp / t_gd if t_gd > 0 else math.inf
    print()
    print("speed ratio SciPy / geardyn: %.3g x   (target >= 300 x: %s)"
          % (ratio, "met" if ratio >= 300 else "NOT met"))
    print("  (SciPy: the sweep loop; geardyn: the whole process, incl. start-up, input, CSV,")
    print("   JSON and plots, timed with date +%s.%N around it; run.sh passes the median of")
    print("   BENCH_GD_RUNS runs)")
    if t_gd_run:
        print("compute-only ratio (SciPy sweep loop / geardyn sweep loop, run_time_s %.3f s): "
              "%.3g x" % (t_gd_run, t_sp / t_gd_run))
    print("max relative K_v difference: %.3e at %s   (limit %.0f %%: %s)"
          % (worst[0], worst[1], 100 * a.kv_tol, "ok" if worst[0] <= a.kv_tol else "FAILED"))
    return 0 if worst[0] <= a.kv_tol else 1


if __name__ == "__main__":
    sys.exit(main())

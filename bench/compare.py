#!/usr/bin/python3
# geardyn benchmark: compares a geardyn sweep (sweep.csv, summary.json) with the SciPy peer's
# sweep (bench/scipy_model.py --csv/--json) point by point and prints the table of figures.
# Optionally a second geardyn run of the same sweep (--alt-*, e.g. with SciPy's step-size
# controller, --set solver.pi_beta=0) gets its own column and ratios next to the first.
# Exit status 1 if K_v (of either geardyn run) differs by more than --kv-tol (relative) at
# any point, 2 on bad input.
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
    ap.add_argument("--alt-csv", help="a second geardyn run of the same sweep: sweep.csv")
    ap.add_argument("--alt-json", help="... its summary.json")
    ap.add_argument("--alt-seconds", type=float, help="... its wall time")
    ap.add_argument("--alt-compute-seconds", type=float,
                    help="... its compute time (default: run_time_s of its summary)")
    ap.add_argument("--alt-label", default="geardyn (2)", help="... its column title")
    ap.add_argument("--alt-note", help="... what it is, printed with its speed ratio")
    a = ap.parse_args()
    alt_args = (a.alt_csv, a.alt_json, a.alt_seconds)
    if any(x is not None for x in alt_args) and not all(x is not None for x in alt_args):
        print("compare: --alt-csv, --alt-json and --alt-seconds go together", file=sys.stderr)
        return 2

    sp = read_sweep(a.scipy_csv)
    with open(a.scipy_json) as f:
        sj = json.load(f)
    # the geardyn runs: (column title, sweep rows, summary, wall s, compute s)
    runs = []
    for csv_path, json_path, secs, comp, label in (
            (a.geardyn_csv, a.geardyn_json, a.geardyn_seconds, a.geardyn_compute_seconds, None),
            (a.alt_csv, a.alt_json, a.alt_seconds, a.alt_compute_seconds, a.alt_label)):
        if csv_path is None:
            continue
        gd = read_sweep(csv_path)
        with open(json_path) as f:
            gj = json.load(f)
        missing = sorted(set(sp) - set(gd))
        if missing:
            print("compare: %s has no point for %s" % (csv_path, missing[:5]), file=sys.stderr)
            return 2
        if label is None:
            label = "geardyn " + gj.get("inputs", {}).get("solver", {}).get("method", "dopri5")
        runs.append((label, gd, gj, secs, comp or find_key(gj, "run_time_s")))
    alt = len(runs) > 1

    print("Point by point (K_v = max F / F_s over the recorded cycles; loss = contact-loss "
          "fraction)")
    head = "%-5s %9s %12s %12s %10s %8s %8s" % ("dir", "rpm", "Kv scipy", "Kv geardyn",
                                                 "rel diff", "loss sp", "loss gd")
    if alt:
        head += " %12s %10s" % ("Kv " + runs[1][0].replace("geardyn ", "gd "), "rel diff")
    print(head)
    worst = [(0.0, None) for _ in runs]
    rows = []
    order = [k for k in sp]  # scipy order = sweep order (up increasing, down decreasing)
    for key in order:
        s, g = sp[key], runs[0][1][key]
        ks, kg = float(s["dynamic_factor"]), float(g["dynamic_factor"])
        rel = abs(kg - ks) / abs(ks)
        ls, lg = float(s["contact_loss_fraction"]), float(g["contact_loss_fraction"])
        line = "%-5s %9.1f %12.6f %12.6f %9.2e %8.3f %8.3f" % (key[0], key[1], ks, kg, rel, ls, lg)
        rels = [rel]
        row = (key[0], key[1], ks, kg, rel, ls, lg)
        if alt:
            ka = float(runs[1][1][key]["dynamic_factor"])
            rels.append(abs(ka - ks) / abs(ks))
            line += " %12.6f %9.2e" % (ka, rels[1])
            row += (ka, rels[1])
        if max(rels) > a.kv_tol:
            line += "  <-- > %.0f %%" % (100 * a.kv_tol)
        print(line)
        rows.append(row)
        for i, r in enumerate(rels):
            if r > worst[i][0]:
                worst[i] = (r, key)
    if a.table:
        with open(a.table, "w") as f:
            f.write("direction,speed_rpm,kv_scipy,kv_geardyn,rel_diff,loss_scipy,loss_geardyn%s\n"
                    % (",kv_alt,rel_diff_alt" if alt else ""))
            for r in rows:
                f.write(",".join(["%s"] + ["%.9g"] * (len(r) - 1)) % r + "\n")

    t_sp = sj["wall_time_s"]
    cycles = sj["mesh_cycles"]
    print()
    print("Same sweep, same tolerance (rtol %s, atol %s): %d points, %d mesh cycles"
          % (sj.get("rtol", "1e-8"), sj.get("atol", "1e-12"), sj["points"], cycles))
    sp_label = "SciPy " + sj.get("method", "RK45")

    def line(label, sp_cell, cells):
        print("%-34s %16s" % (label, sp_cell) + "".join(" %16s" % c for c in cells))

    def per_run(fmt, fn):
        """One cell per geardyn run: fmt % fn(run), or n/a where fn gives None."""
        out = []
        for r in runs:
            v = fn(r)
            out.append(fmt % v if v is not None else "n/a")
        return out

    steps = lambda r: find_key(r[2], "steps")
    rhs = lambda r: find_key(r[2], "rhs_evals")
    line("", sp_label, [r[0] for r in runs])
    # (the first row mixes on purpose: SciPy's wall_time_s is its sweep loop, geardyn's the
    # whole process; the rows after it and the ratios below say which is which)
    line("time, s (SciPy loop, gd process)", "%.3f" % t_sp, ["%.3f" % r[3] for r in runs])
    if all(r[4] for r in runs):
        line("compute time, s (sweep loop)", "%.3f" % t_sp, ["%.3f" % r[4] for r in runs])
    line("accepted steps", "%d" % sj["steps"], per_run("%d", steps))
    line("steps per mesh cycle", "%.1f" % sj["steps_per_mesh_cycle"],
         per_run("%.1f", lambda r: steps(r) / cycles if steps(r) else None))
    line("rhs evaluations", "%d" % sj["rhs_evals"], per_run("%d", rhs))
    line("ns per rhs eval (time / evals)", "%.0f" % sj["ns_per_rhs_eval_total"],
         per_run("%.0f", lambda r: r[3] / rhs(r) * 1e9 if rhs(r) else None))
    if all(rhs(r) and r[4] for r in runs):
        line("ns per rhs eval (compute / evals)", "%.0f" % sj["ns_per_rhs_eval_total"],
             ["%.0f" % (r[4] / rhs(r) * 1e9) for r in runs])
    if not all(rhs(r) for r in runs) and all(steps(r) for r in runs):
        # dopri5 with FSAL: 6 evaluations per accepted step (plus rejected ones)
        line("ns per step (time / steps)", "%.0f" % (t_sp / sj["steps"] * 1e9),
             ["%.0f" % (r[3] / steps(r) * 1e9) for r in runs])
    line("ns per bare python rhs call", "%.0f" % sj["ns_per_bare_rhs_call"], ["" for _ in runs])
    line("max relative K_v difference", "", ["%.3e" % w[0] for w in worst])

    ratio = t_sp / runs[0][3] if runs[0][3] > 0 else math.inf
    t_gd_run = runs[0][4]
    print()
    # The target (>= 300 x on the same sweep) is judged on the same work: SciPy's
    # sweep loop against geardyn's (run_time_s); run.sh adds whole process against whole
    # process with the same output files. The whole geardyn process with its plots does more
    # than the SciPy script (start-up, input, 2 PNG + 2 SVG) and is shown for what it is.
    if t_gd_run:
        same = t_sp / t_gd_run
        print("speed ratio, the same work (SciPy sweep loop / geardyn sweep loop, run_time_s "
              "%.3f s): %.3g x   (target >= 300 x: %s)"
              % (t_gd_run, same, "met" if same >= 300 else "NOT met"))
    print("speed ratio SciPy sweep loop / geardyn whole process with plots: %.3g x" % ratio)
    print("  (geardyn: start-up, input, the sweep, CSV, JSON and 2 PNG + 2 SVG plots, timed")
    print("   with date +%s.%N around it; run.sh passes the median of BENCH_GD_RUNS runs)")
    if alt:
        label, _, _, t_alt, t_alt_run = runs[1]
        print("speed ratio SciPy sweep loop / %s%s: %.3g x whole process%s   (%s: %.3g x%s)"
              % (label, " (%s)" % a.alt_note if a.alt_note else "",
                 t_sp / t_alt if t_alt > 0 else math.inf,
                 ", %.3g x compute-only" % (t_sp / t_alt_run) if t_alt_run else "",
                 runs[0][0], ratio, ", %.3g x" % (t_sp / t_gd_run) if t_gd_run else ""))
    ok = True
    for r, w in zip(runs, worst):
        ok = ok and w[0] <= a.kv_tol
        print("max relative K_v difference, %s: %.3e at %s   (limit %.0f %%: %s)"
              % (r[0], w[0], w[1], 100 * a.kv_tol, "ok" if w[0] <= a.kv_tol else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

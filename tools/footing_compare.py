#!/usr/bin/env python3
"""Pressure at fixed settlement ratios, and bearing capacity ratios, for footing runs.

Usage:
  tools/footing_compare.py RUN_DIR [RUN_DIR ...] [--ratios 0.02,0.05,0.1,0.15] [--reference RUN_DIR]
                           [--csv OUT.csv]

Each RUN_DIR is the -out_dir of a `fedem -study footing` run (load_settlement.csv and
summary.json). For every run the pressure q at each settlement ratio s/B is interpolated linearly
between the increments held in equilibrium (converged = 1), starting from the seated footing
(s = 0 at -footing_seat_pressure), then on along the settlement-controlled tail
(load_settlement_tail.csv, -footing_tail_settlement) if the run has one; a ratio beyond the last
point is "-" (not reached).
fedem's summary.json reports the same interpolation at 0.02, 0.05, 0.1 and 0.15
(pressure_at_s_over_B_kPa).
The ultimate is summary.json's bearing_capacity_kPa. The bearing capacity ratio BCR of each run
is its q over the reference run's at the same s/B (the reference: --reference, else the run
with -fe_grid_layers 0, else the first run).
"""
import argparse
import csv
import json
import os
import re
import sys


def fail(message):
    print(f"footing_compare.py: {message}", file=sys.stderr)
    sys.exit(2)


def option(options, name, default):
    """The value of -name in summary.json's options string, or default."""
    m = re.search(r"(?:^|\s)-" + re.escape(name) + r"\s+(\S+)", options)
    return m.group(1) if m else default


def read_run(path):
    """(label, sheets, B (m), [(s/B, q kPa)] held, from the seated footing, ultimate kPa)."""
    summary_path = os.path.join(path, "summary.json")
    curve_path = os.path.join(path, "load_settlement.csv")
    for p in (summary_path, curve_path):
        if not os.path.isfile(p):
            fail(f"{p}: no such file (is {path} a footing run's -out_dir?)")
    with open(summary_path) as f:
        summary = json.load(f)
    results = summary.get("results", summary)
    if results.get("study") != "footing":
        fail(f"{summary_path}: not a footing study (study = {results.get('study')})")
    options = summary.get("options", "")
    seat = float(option(options, "footing_seat_pressure", "1e3")) * 1e-3
    points = [(0.0, seat)]
    with open(curve_path) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        for r in rows:
            if int(r["converged"]) == 1:
                points.append((float(r["s_over_B"]), float(r["pressure_kPa"])))
    points += read_tail(path)
    sheets = int(results.get("geogrid_sheets", option(options, "fe_grid_layers", "0")))
    return {
        "run": path,
        "sheets": sheets,
        "width": float(results.get("footing_width_m", 0.076)),
        "points": points,
        "ultimate": float(results.get("bearing_capacity_kPa", float("nan"))),
        "failed": bool(results.get("failure_reached", False)),
    }


def read_tail(path):
    """[(s/B, q kPa)] of the settlement-controlled tail (the rows' window means), or []."""
    tail_path = os.path.join(path, "load_settlement_tail.csv")
    if not os.path.isfile(tail_path):
        return []
    with open(tail_path) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return [(float(r["s_over_B"]), float(r["pressure_kPa"])) for r in rows]


def pressure_at(points, ratio):
    """q (kPa) at s/B = ratio, linear between the held points; None beyond the last one."""
    for (s0, q0), (s1, q1) in zip(points, points[1:]):
        if s0 <= ratio <= s1:
            return q0 if s1 == s0 else q0 + (q1 - q0) * (ratio - s0) / (s1 - s0)
    return None


def table(runs, ratios, reference):
    ref = runs[reference]
    header = ["run", "N"] + [f"q(s/B={r:g})" for r in ratios] + ["q_u"]
    header += [f"BCR({r:g})" for r in ratios] + ["BCR(u)"]
    out = []
    for run in runs:
        qs = [pressure_at(run["points"], r) for r in ratios]
        ref_qs = [pressure_at(ref["points"], r) for r in ratios]
        bcr = [q / q0 if q is not None and q0 else None for q, q0 in zip(qs, ref_qs)]
        bcr_u = run["ultimate"] / ref["ultimate"] if ref["ultimate"] else None
        out.append([run["run"], run["sheets"]] + qs + [run["ultimate"]] + bcr + [bcr_u])
    return header, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--ratios", default="0.02,0.05,0.1,0.15")
    ap.add_argument("--reference")
    ap.add_argument("--csv")
    a = ap.parse_args()
    try:
        ratios = [float(x) for x in a.ratios.split(",") if x]
    except ValueError:
        fail(f"--ratios '{a.ratios}': give numbers separated by commas, e.g. 0.02,0.05,0.1")
    runs = [read_run(p) for p in a.runs]
    if a.reference:
        matches = [k for k, r in enumerate(runs) if os.path.samefile(r["run"], a.reference)]
        if not matches:
            fail(f"--reference {a.reference} is not one of the runs given")
        reference = matches[0]
    else:
        unreinforced = [k for k, r in enumerate(runs) if r["sheets"] == 0]
        reference = unreinforced[0] if unreinforced else 0
    header, rows = table(runs, ratios, reference)

    def cell(v):
        if v is None:
            return "-"
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    widths = [max(len(cell(r[k])) for r in rows + [header]) for k in range(len(header))]
    for r in [header] + rows:
        print("  ".join(cell(v).rjust(w) for v, w in zip(r, widths)))
    print(f"(BCR against {runs[reference]['run']}; q in kPa; '-': settlement not reached)")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows([["" if v is None else v for v in r] for r in rows])


if __name__ == "__main__":
    main()

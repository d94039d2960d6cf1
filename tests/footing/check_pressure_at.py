#!/usr/bin/env python3
"""summary.json's pressure_at_s_over_B_kPa of a footing run against a hand interpolation of its
load_settlement.csv, and against tools/footing_compare.py on the same run.

By hand: the held rows (converged = 1) in their order, after the seated footing (s/B = 0 at the
seating pressure), then the settlement-controlled tail's rows (load_settlement_tail.csv) if the run
has one; q at each ratio linear between the two points around it; null beyond the last point. The CSV prints s/B with 6 significant digits, so the summary (computed from the
unrounded settlements) is compared with a relative slack of 1e-4.

Usage: check_pressure_at.py OUT_DIR TOOLS_DIR
Exit 0: the summary, the hand values and the tool agree, and at least one ratio was reached.
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

RATIOS = ("0.02", "0.05", "0.1", "0.15")


def hand(points, ratio):
    for (s0, q0), (s1, q1) in zip(points, points[1:]):
        if s0 <= ratio <= s1:
            return q0 if s1 == s0 else q0 + (q1 - q0) * (ratio - s0) / (s1 - s0)
    return None


def main():
    out_dir, tools = sys.argv[1], sys.argv[2]
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    m = re.search(r"(?:^|\s)-footing_seat_pressure\s+(\S+)", summary["options"])
    seat = float(m.group(1)) * 1e-3 if m else 1.0
    points = [(0.0, seat)]
    with open(os.path.join(out_dir, "load_settlement.csv")) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            if int(r["converged"]) == 1:
                points.append((float(r["s_over_B"]), float(r["pressure_kPa"])))
    tail = os.path.join(out_dir, "load_settlement_tail.csv")
    if os.path.isfile(tail):
        with open(tail) as f:
            for r in csv.DictReader(line for line in f if not line.startswith("#")):
                points.append((float(r["s_over_B"]), float(r["pressure_kPa"])))
    print("held points (s/B, q kPa):", ", ".join(f"({s:.5g}, {q:g})" for s, q in points))
    got = summary["results"]["pressure_at_s_over_B_kPa"]
    with tempfile.TemporaryDirectory() as tmp:
        table = os.path.join(tmp, "cmp.csv")
        subprocess.run([sys.executable, os.path.join(tools, "footing_compare.py"), out_dir, "--ratios",
                        ",".join(RATIOS), "--csv", table], check=True, capture_output=True)
        with open(table) as f:
            tool = next(csv.DictReader(f))
    bad, reached = 0, 0
    for key in RATIOS:
        want = hand(points, float(key))
        summ, by_tool = got.get(key, "missing"), tool[f"q(s/B={float(key):g})"]
        by_tool = None if by_tool == "" else float(by_tool)
        if want is None:
            ok = summ is None and by_tool is None
        else:
            reached += 1
            ok = (isinstance(summ, float) and abs(summ - want) <= 1e-4 * abs(want)
                  and by_tool is not None and abs(by_tool - want) <= 1e-9 * abs(want))
        print(("ok  " if ok else "FAIL"), f"s/B = {key}: summary {summ}, hand {want}, footing_compare.py {by_tool}")
        bad += not ok
    if reached == 0:
        print("FAIL: the run reached none of the ratios: nothing was compared")
        bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

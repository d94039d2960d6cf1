#!/usr/bin/env python3
"""tools/footing_compare.py against a hand interpolation, on two synthetic footing runs.

N = 0: seated at 1 kPa, held rows (s/B, q) = (0.01, 10), (0.04, 40), (0.08, 60), then a failed
row; N = 1: (0.02, 30), (0.12, 90). At s/B = 0.05: N = 0 is 40 + 20 (0.01 / 0.04) = 45, N = 1 is
30 + 60 (0.03 / 0.1) = 48, BCR 48 / 45. At 0.02: N = 0 is 10 + 30 / 3 = 20, N = 1 is 30. At 0.1
N = 0 has not got there ("-"); N = 1 is 78.
"""
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
tool = os.path.join(here, "..", "..", "tools", "footing_compare.py")


def run_dir(root, name, sheets, rows, capacity):
    d = os.path.join(root, name)
    os.makedirs(d)
    summary = {"options": f"-footing_seat_pressure 1e3 -fe_grid_layers {sheets} -footing_width 0.076",
               "results": {"study": "footing", "geogrid_sheets": sheets, "footing_width_m": 0.076,
                           "bearing_capacity_kPa": capacity, "failure_reached": True}}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(d, "load_settlement.csv"), "w") as f:
        f.write("# synthetic\npressure_kPa,settlement_mm,s_over_B,converged\n")
        for s, q, c in rows:
            f.write(f"{q},{s * 76},{s},{c}\n")
    return d


with tempfile.TemporaryDirectory() as root:
    n0 = run_dir(root, "N0", 0, [(0.01, 10, 1), (0.04, 40, 1), (0.08, 60, 1), (0.2, 70, 0)], 60)
    n1 = run_dir(root, "N1", 1, [(0.02, 30, 1), (0.12, 90, 1)], 90)
    out = os.path.join(root, "cmp.csv")
    p = subprocess.run([sys.executable, tool, n1, n0, "--ratios", "0.02,0.05,0.1", "--csv", out],
                       capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode != 0:
        sys.exit("FAIL: the tool failed")
    import csv
    rows = {int(r["N"]): r for r in csv.DictReader(open(out))}
    want = {0: {"q(s/B=0.02)": 20, "q(s/B=0.05)": 45, "q(s/B=0.1)": None, "BCR(u)": 1.0},
            1: {"q(s/B=0.02)": 30, "q(s/B=0.05)": 48, "q(s/B=0.1)": 78, "BCR(0.05)": 48 / 45, "BCR(u)": 1.5}}
    bad = 0
    for n, checks in want.items():
        for key, value in checks.items():
            got = rows[n][key]
            ok = got == "" if value is None else abs(float(got) - value) < 1e-9
            print(("ok  " if ok else "FAIL"), f"N = {n} {key}: {got!r}, hand {value}")
            bad += not ok
    sys.exit(1 if bad else 0)

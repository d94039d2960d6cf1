#!/usr/bin/env python3
"""tools/footing_ensemble.py on a synthetic ensemble (three seeds, N = 0 and 1, finished runs: the
tool only collects them), against the statistics module.

Each run: seated at 1 kPa, held rows (s/B, q) = (0.02, a), (0.06, b), the ultimate b. N = 0:
(a, b) = (20, 100), (22, 110), (24, 120); N = 1: (30, 130), (26, 125), (36, 150). q(0.05) is
a + (b - a) 0.75. The bearing capacity ratios are paired by seed: q_u 1.3, 125/110, 1.25, whose
95 % interval (t = 4.303 for 2 degrees of freedom) lies above 1: "yes"; at 0.1 no run got there.
"""
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
tool = os.path.join(here, "..", "..", "tools", "footing_ensemble.py")
runs = {0: [(20, 100), (22, 110), (24, 120)], 1: [(30, 130), (26, 125), (36, 150)]}

with tempfile.TemporaryDirectory() as root:
    for n, cases in runs.items():
        for seed, (a, b) in enumerate(cases, 1):
            d = os.path.join(root, f"N{n}_seed{seed}")
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump({"options": f"-footing_seat_pressure 1e3 -fe_grid_layers {n}",
                           "results": {"study": "footing", "geogrid_sheets": n, "footing_width_m": 0.076,
                                       "bearing_capacity_kPa": b, "failure_reached": True}}, f)
            with open(os.path.join(d, "load_settlement.csv"), "w") as f:
                f.write("# synthetic\npressure_kPa,settlement_mm,s_over_B,converged\n")
                f.write(f"{a},{0.02 * 76},0.02,1\n{b},{0.06 * 76},0.06,1\n")
    p = subprocess.run([sys.executable, tool, "--out", root, "--seeds", "3", "--sheets", "0,1", "--dry-run",
                        "--ratios", "0.05,0.1", "--fedem", "fedem"], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode != 0:
        sys.exit("FAIL: the tool failed")
    rows = {(r["quantity"], r["of"]): r for r in csv.DictReader(open(os.path.join(root, "ensemble_stats.csv")))}

bad = 0


def expect(key, values, verdict=None):
    global bad
    r = rows[key]
    mean, sd = statistics.mean(values), statistics.stdev(values)
    half = 4.303 * sd / math.sqrt(len(values))
    ok = (int(r["n"]) == len(values) and abs(float(r["mean"]) - mean) < 1e-9 and abs(float(r["sd"]) - sd) < 1e-9
          and abs(float(r["lo95"]) - (mean - half)) < 1e-9 and abs(float(r["hi95"]) - (mean + half)) < 1e-9
          and (verdict is None or r["verdict"] == verdict))
    print("ok  " if ok else "FAIL", key, dict(r), "hand:", mean, sd, mean - half, mean + half, verdict)
    bad += not ok


expect(("q_u", "N=0"), [100, 110, 120])
expect(("q(0.05)", "N=1"), [a + (b - a) * 0.75 for a, b in runs[1]])
expect(("q_u", "BCR N=1"), [130 / 100, 125 / 110, 150 / 120], "yes (95 %)")
r = rows[("q(0.1)", "N=0")]
ok = int(r["n"]) == 0 and r["mean"] == ""
print("ok  " if ok else "FAIL", "q(0.1) not reached by any run:", dict(r))
bad += not ok
sys.exit(1 if bad else 0)

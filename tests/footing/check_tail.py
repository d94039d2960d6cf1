#!/usr/bin/env python3
"""The settlement-controlled tail of a footing run (-footing_tail_settlement): its rows against the
motion the study prescribes and the summary.

- It starts from the last state held: after m steps of the tail the footing has moved v dt (m - 1)
  (v = -footing_tail_speed; a prescribed body sits, during a step, where its law puts it at the
  step's start), so row n (every k = -footing_tail_record_every steps) is at the last held row's
  settlement plus v dt (n k - 1): exact but for the CSV's 6 digits; and k steps apart;
- it ends on the first row at or beyond -footing_tail_settlement x B;
- the pressures are positive (the grains push the base up) and above a tenth of the last held
  pressure (the soil still bears the footing it was holding);
- summary.json: tail_rows, tail_settlement_reached_over_B and tail_peak_pressure_kPa are the rows'.

Usage: check_tail.py OUT_DIR
Exit 0 when every check holds.
"""
import csv
import json
import os
import re
import sys


def rows_of(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(l for l in f if not l.startswith("#"))]


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    options, results = summary["options"], summary["results"]

    def opt(name, default=None):
        m = re.search(r"(?:^|\s)-" + name + r"\s+(\S+)", options)
        if m is None and default is None:
            sys.exit(f"FAIL: the run has no -{name}")
        return float(m.group(1)) if m else default

    B, v = opt("footing_width"), opt("footing_tail_speed", 2.5e-3)
    k, target = opt("footing_tail_record_every", 500), opt("footing_tail_settlement")
    dt = results["dt"]
    held = [r for r in rows_of(os.path.join(out, "load_settlement.csv")) if r["converged"] == 1]
    tail = rows_of(os.path.join(out, "load_settlement_tail.csv"))
    bad = []

    def check(ok, what):
        if not ok:
            bad.append(what)

    check(len(held) > 0 and len(tail) > 1, f"{len(held)} held rows, {len(tail)} tail rows")
    if bad:
        print("FAIL:", bad[0])
        return 1
    step = 1e3 * v * dt * k  # mm per row
    s0, q_held = held[-1]["settlement_mm"], held[-1]["pressure_kPa"]
    for n, r in enumerate(tail):
        s = s0 + 1e3 * v * dt * ((n + 1) * k - 1)
        where = f"tail row {n + 1} (s = {r['settlement_mm']:g} mm)"
        check(abs(r["settlement_mm"] - s) <= 2e-5 * s + 1e-6,
              f"{where}: {s:.6g} mm expected, the held state's {s0:g} mm plus {(n + 1) * k - 1:g} steps at {v:g} m/s")
        if n > 0:
            check(r["step"] - tail[n - 1]["step"] == k, f"{where}: {r['step'] - tail[n - 1]['step']:g} steps after "
                  f"the row before, not {k:g}")
        check(r["pressure_kPa"] > 0.1 * q_held and r["last_pressure_kPa"] > 0,
              f"{where}: pressure {r['pressure_kPa']:g} kPa (last sample {r['last_pressure_kPa']:g}), the state "
              f"held before bore {q_held:g}")
    check(tail[-1]["s_over_B"] >= target * (1 - 1e-5) and tail[-2]["s_over_B"] < target,
          f"the tail ends at s/B = {tail[-1]['s_over_B']:g} (the row before {tail[-2]['s_over_B']:g}), "
          f"not on the first row at {target:g}")
    peak = max(r["pressure_kPa"] for r in tail)
    check(results.get("tail_rows") == len(tail), f"summary: tail_rows {results.get('tail_rows')}, {len(tail)} rows")
    check(abs(results.get("tail_settlement_reached_over_B", -1) - tail[-1]["s_over_B"]) <= 1e-5,
          f"summary: tail_settlement_reached_over_B {results.get('tail_settlement_reached_over_B')}")
    check(abs(results.get("tail_peak_pressure_kPa", -1) - peak) <= 1e-5 * peak,
          f"summary: tail_peak_pressure_kPa {results.get('tail_peak_pressure_kPa')}, the rows' {peak:g}")
    print(f"tail: {len(tail)} rows from s = {s0:g} mm (held at {q_held:g} kPa) to "
          f"{tail[-1]['settlement_mm']:g} mm, {step:g} mm a row; pressure {tail[0]['pressure_kPa']:g} -> "
          f"{tail[-1]['pressure_kPa']:g} kPa, peak {peak:g}")
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Two footing runs gave the same curve: load_settlement.csv, geogrid_profiles.csv and the tail's
load_settlement_tail.csv are the same text, every column but wall_seconds (the wall-clock time of an increment, which no two runs
share), and summary.json agrees on the bearing capacity and its bracket, the go-backs, the final
settlement (full precision), the number of increments, the field file of -footing_field_pressure,
the pressures at fixed s/B and K0 at release. The engine is rank-count independent and its checkpoints restore
the state bitwise, so the runs compared here (np 1 against np 2, interrupted and resumed against
uninterrupted) must agree to the last printed digit.

Usage: same_curve.py REFERENCE_DIR OTHER_DIR WHAT [COLUMNS]
  COLUMNS: load_settlement.csv columns not compared besides wall_seconds (comma-separated: those
  an earlier fedem's checkpoint did not keep, for a run resumed from one)
"""
import json
import os
import sys


def lines(path, drop=()):
    out = []
    with open(path) as f:
        text = [l.rstrip("\n") for l in f if not l.startswith("#")]
    header = text[0].split(",")
    keep = [k for k, name in enumerate(header) if name not in drop]
    for l in text:
        cells = l.split(",")
        out.append(",".join(cells[k] for k in keep))
    return out


def main():
    ref, other, what = sys.argv[1:4]
    # Columns an earlier fedem's checkpoint did not keep (its rows carry -1 there when resumed).
    unkept = tuple(sys.argv[4].split(",")) if len(sys.argv) > 4 else ()
    status = 0
    for name, drop in (("load_settlement.csv", ("wall_seconds",) + unkept), ("geogrid_profiles.csv", ()),
                       ("load_settlement_tail.csv", ())):
        a, b = os.path.join(ref, name), os.path.join(other, name)
        if not os.path.exists(a) and not os.path.exists(b):
            continue
        if not os.path.exists(a) or not os.path.exists(b):
            status = 1
            print(f"FAIL: {what}: {name} in only one of {ref}, {other}")
            continue
        la, lb = lines(a, drop), lines(b, drop)
        if la == lb:
            print(f"ok: {what}: {name}: {len(la) - 1} rows identical" + (f" (but {', '.join(drop)})" if drop else ""))
            continue
        status = 1
        print(f"FAIL: {what}: {name} differs ({len(la) - 1} rows against {len(lb) - 1})")
        for k in range(max(len(la), len(lb))):
            x = la[k] if k < len(la) else "(none)"
            y = lb[k] if k < len(lb) else "(none)"
            if x != y:
                print(f"  first difference, line {k + 1}:\n    {ref}: {x}\n    {other}: {y}")
                break
    with open(os.path.join(ref, "summary.json")) as f:
        sa = json.load(f)["results"]
    with open(os.path.join(other, "summary.json")) as f:
        sb = json.load(f)["results"]
    for key in ("bearing_capacity_kPa", "bearing_capacity_bracket_kPa", "go_backs", "final_settlement_mm",
                "increments", "failure_reached", "particles", "geogrid_fields_at_field_pressure",
                "pressure_at_s_over_B_kPa", "k0_at_release", "tail_rows", "tail_peak_pressure_kPa"):
        if sa.get(key) != sb.get(key):
            status = 1
            print(f"FAIL: {what}: summary {key}: {sa.get(key)!r} against {sb.get(key)!r}")
    if status == 0:
        print(f"ok: {what}: bearing capacity {sa['bearing_capacity_kPa']:g} kPa, final settlement "
              f"{sa['final_settlement_mm']!r} mm in both")
    return status


if __name__ == "__main__":
    sys.exit(main())

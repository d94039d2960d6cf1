#!/usr/bin/env python3
"""The bearing capacity's bracket of footing runs (summary.json): with one run, it failed, went
back to the held state at least once and closed the bracket [held, failed] to -footing_resolution
(default 2.5 kPa); with two runs (the same fixture at two load increments), their bearing
capacities agree: the same bracket, overlapping brackets, or held ends within the resolution.

Usage: check_bracket.py RUN_DIR [OTHER_RUN_DIR]
"""
import json
import os
import re
import sys


def bracket(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    r = summary["results"]
    m = re.search(r"(?:^|\s)-footing_resolution\s+(\S+)", summary["options"])
    res = 1e-3 * float(m.group(1)) if m else 2.5
    held, failed = r["bearing_capacity_bracket_kPa"]
    print(f"{run}: bearing capacity {r['bearing_capacity_kPa']:g} kPa, bracket [{held:g}, {failed}] kPa, "
          f"{r['go_backs']} go-back(s), resolved: {r['bearing_capacity_resolved']}")
    return held, failed, res, r


def main():
    runs = sys.argv[1:]
    held, failed, res, r = bracket(runs[0])
    bad = []
    if failed is None or not r["failure_reached"]:
        bad.append("the run did not fail: no bracket")
    elif len(runs) == 1:
        if not (r["bearing_capacity_resolved"] and failed - held <= res * (1 + 1e-9)):
            bad.append(f"the bracket is {failed - held:g} kPa wide, more than the resolution {res:g} kPa")
        if r["go_backs"] < 1:
            bad.append("the run never went back to a held state")
        if abs(r["bearing_capacity_kPa"] - held) > 1e-9:
            bad.append("the bearing capacity is not the bracket's held end")
    else:
        held2, failed2, _, r2 = bracket(runs[1])
        if failed2 is None:
            bad.append(f"{runs[1]} did not fail")
        else:
            overlap = held < failed2 and held2 < failed
            close = abs(held - held2) <= res * (1 + 1e-9)
            print(f"brackets overlap: {overlap}; held ends {abs(held - held2):g} kPa apart (resolution {res:g})")
            if not (overlap or close):
                bad.append("the two increments' bearing capacities disagree by more than the resolution")
    for b in bad:
        print("FAIL:", b)
    if not bad:
        print("OK")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

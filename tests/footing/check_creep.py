#!/usr/bin/env python3
"""A footing run's increments held only at rest: in the run's log, a check that passed (one window
at rest) followed by one that did not is a stalled but creeping state, rejected; the run must show
at least one, and in each the footing settled on after it (the increment's row, held or failed,
ends below the settlement at the rejection), and a held row counts it in rejected_holds.

Usage: check_creep.py RUN_DIR   (its log in RUN_DIR.log, as tests/footing/run.sh writes it)
"""
import csv
import re
import sys


def main():
    run = sys.argv[1]
    stage, rejected = None, []
    with open(run + ".log") as f:
        for line in f:
            m = re.match(r"^\[footing\] stage (\d+): ", line)
            if m:
                stage = int(m.group(1))
            m = re.match(r"^\[footing\] (q = [0-9.e+-]+ kPa): (\d+) check\(s\) in a row passed, the one at \+(\d+) "
                         r"steps not .*not at rest at s = ([0-9.e+-]+) mm$", line)
            if m:
                rejected.append((stage, m.group(1), int(m.group(2)), int(m.group(3)), float(m.group(4))))
    with open(run + "/load_settlement.csv") as f:
        rows = {int(r["increment"]): r for r in csv.DictReader(l for l in f if not l.startswith("#"))}
    bad = 0
    for stage, label, passed, at, s in rejected:
        r = rows.get(stage)
        if r is None:  # the release (stage 0) has no row
            print(f"stage {stage} ({label}): {passed} check(s) passed, then not at +{at} steps, s = {s:g} mm")
            continue
        moved = float(r["settlement_mm"]) - s
        ok = moved > 0 and (int(r["converged"]) == 0 or int(r["rejected_holds"]) >= 1)
        print(("ok  " if ok else "FAIL"),
              f"{label}: {passed} check(s) passed, not the one at +{at} steps (s = {s:.4f} mm); the increment "
              f"{'held' if int(r['converged']) else 'failed'} after {r['steps']} steps at s = {r['settlement_mm']} mm "
              f"({moved:+.4f} mm more), rejected_holds {r['rejected_holds']}")
        bad += not ok
    in_rows = [r for r in rejected if r[0] in rows]
    if not in_rows:
        print("FAIL: no increment had a passing check followed by a failing one: nothing shown")
        bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

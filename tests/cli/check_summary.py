#!/usr/bin/env python3
"""Checks a condition on a run's summary.json: the expression is evaluated with the summary's
keys as variables, those of its "results" object included (and abs, min, max). Prints the values
it used.
Usage: check_summary.py SUMMARY.json EXPRESSION"""
import json
import sys

path, expression = sys.argv[1], sys.argv[2]
try:
    with open(path) as f:
        summary = json.load(f)
except (OSError, ValueError) as e:
    print(f"FAIL: cannot read {path}: {e}")
    sys.exit(1)
names = dict(summary)
names.update(summary.get("results", {}))
used = {k: v for k, v in names.items() if k in expression}
try:
    ok = eval(expression, {"__builtins__": {}, "abs": abs, "min": min, "max": max}, names)
except Exception as e:  # a missing key is a failure, with its name
    print(f"FAIL: {expression}: {e}")
    sys.exit(1)
print(("ok" if ok else "FAIL") + f": {expression} with {used}")
sys.exit(0 if ok else 1)

#!/usr/bin/env python3
"""Checks a footing study's load_settlement.csv (and geogrid_profiles.csv, summary.json) against
the options the run was given (summary.json's "options": the -footing_* values of its command
line and deck):
  - every row held in equilibrium (converged = 1) was recorded with its measures within the
    tolerances: unbalanced-force ratio < -footing_tolerance over all particles and over the
    mechanism's, FE residual ratio < -footing_fe_tolerance (with a geogrid, when asked), footing
    speed < -footing_rest_speed, sheets' speed < -footing_sheet_rest_speed, the pressure over the
    check window within -footing_pressure_tolerance x max(q, -footing_increment) of the target, on
    an equilibrium check (steps a multiple of -footing_check_every, at least
    -footing_hold_checks of them, at most -footing_max_steps);
  - the pressures are the targets the schedule gives (the first increment, halved after an
    increment other than the first held that settled more than -footing_refine_settlement x B,
    never below -footing_min_increment, stopping at -footing_field_pressure and
    -footing_max_pressure; after a failed row the middle of the bracket [held, failed], from the
    state held, until the bracket is no wider than -footing_resolution), and each row started
    from the state of the last row held (its start_step), no held row below its settlement;
  - a row without equilibrium (converged = 0) is explained: it settled more than the failure
    rule's limit (-footing_failure_rule secant: -footing_failure_compliance times the curve's secant
    at the held state, its settlement per Pa from the seated footing, per Pa of the increment; for
    the first increment, and under rule settlement, -footing_failure_settlement x B) or ran
    -footing_max_steps; the
    summary reports the failure, the bearing capacity (the last pressure held), the bracket
    [held, failed] and the go-backs; without a failure the loading stopped at a limit;
  - each row's step is the previous row's plus its steps, and names the increment's
    snapshots (particles_<step>.h5, geogrid_<step>.h5);
  - geogrid_profiles.csv has one row per sheet for each increment held; summary.json names the
    geogrid file of the increment held at -footing_field_pressure, and reports K0 at release
    under and beside the footing.
The printed values carry 4 to 6 significant digits, so each bound is compared with a relative
slack of 1e-4 (a measure printed as 5.0000e-02 may be 4.99996e-02 < 5e-2).

Usage: check_curve.py OUT_DIR [--set=OPTION=VALUE ...] [--min-held=N] [--stop=failure|cap|limit]
                      [--expect-failure=TEXT]
  --set replaces an option's value for the check only;
  --min-held: at least N increments held (default 2: a curve);
  --stop: how the loading must have ended (failure: the failure rule's limit, or the bracket
    closed, by a held or a failed row; cap: the step cap, without a bracket; a limit);
  --expect-failure: the check must fail, with a failure that contains TEXT (the tests that show
    the check can fail run it on good rows with a tolerance those rows do not meet).
Exit 0: all checks pass (with --expect-failure: the expected failure was found); 1 otherwise.
"""
import argparse
import json
import os
import re
import sys

SLACK = 1e-4
DEFAULTS = {  # footing_options.hpp's defaults, for options the run did not give
    "-footing_increment": 10e3, "-footing_min_increment": 1.25e3, "-footing_refine_settlement": 0.01,
    "-footing_failure_settlement": 0.05, "-footing_max_settlement": 0.25, "-footing_max_pressure": 2e6,
    "-footing_rest_speed": 1e-4, "-footing_pressure_tolerance": 0.02, "-footing_tolerance": 1e-2,
    "-footing_fe_tolerance": 0, "-footing_check_every": 500, "-footing_max_steps": 200000,
    "-footing_field_pressure": 125e3, "-footing_width": 0.076, "-fe_grid_layers": 1,
    "-footing_failure_compliance": 5, "-footing_resolution": 2.5e3, "-footing_seat_pressure": 1e3,
    "-footing_hold_checks": 3, "-footing_sheet_rest_speed": 1e-4,
}


def read_csv(path):
    rows, header = [], None
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if header is None:
                header = line.split(",")
            else:
                rows.append(dict(zip(header, (float(v) for v in line.split(",")))))
    return header or [], rows


def options_of(summary):
    """-name value pairs of the run's options string (a flag without a value maps to "")."""
    words = summary["options"].split()
    is_name = [re.match(r"^-[A-Za-z_]", w) is not None for w in words]
    given = {}
    for k, w in enumerate(words):
        if is_name[k]:
            given[w] = words[k + 1] if k + 1 < len(words) and not is_name[k + 1] else ""
    return given


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--set", action="append", default=[], metavar="OPTION=VALUE")
    ap.add_argument("--min-held", type=int, default=2)
    ap.add_argument("--stop", choices=("failure", "cap", "limit"))
    ap.add_argument("--expect-failure", metavar="TEXT")
    a = ap.parse_args()
    with open(os.path.join(a.out_dir, "summary.json")) as f:
        summary = json.load(f)
    given = options_of(summary)
    for kv in a.set:
        k, v = kv.split("=", 1)
        given[k] = v

    def opt(name):
        return float(given[name]) if name in given else DEFAULTS[name]

    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    def below(value, bound):
        return value < bound * (1 + SLACK)

    B = opt("-footing_width")
    sheets = int(opt("-fe_grid_layers"))
    header, rows = read_csv(os.path.join(a.out_dir, "load_settlement.csv"))
    for col in ("pressure_kPa", "settlement_mm", "measured_pressure_kPa", "converged", "steps",
                "unbalanced_force_ratio", "fe_residual_ratio", "footing_speed_m_s", "step"):
        check(col in header, f"load_settlement.csv has no column {col}")
    if failures:
        return report(failures, a.expect_failure)
    held = [r for r in rows if r["converged"] == 1]
    check(len(held) >= a.min_held, f"only {len(held)} increment(s) held, the test needs {a.min_held}")

    print(f"{'q kPa':>7} {'s mm':>8} {'steps':>6} {'unbalanced':>10} {'FE res':>9} {'speed m/s':>10} "
          f"{'q meas':>8}  converged")
    tol, fe_tol = opt("-footing_tolerance"), opt("-footing_fe_tolerance")
    rest, p_tol = opt("-footing_rest_speed"), opt("-footing_pressure_tolerance")
    inc, min_inc = opt("-footing_increment"), opt("-footing_min_increment")
    check_every, max_steps = opt("-footing_check_every"), opt("-footing_max_steps")
    refine, fail_s = opt("-footing_refine_settlement"), opt("-footing_failure_settlement")
    max_p, field_p = opt("-footing_max_pressure"), opt("-footing_field_pressure")
    rule, k_sec = given.get("-footing_failure_rule", "secant"), opt("-footing_failure_compliance")
    hold, mech_tol = int(opt("-footing_hold_checks")), tol
    sheet_rest = opt("-footing_sheet_rest_speed")
    res, seat = opt("-footing_resolution"), opt("-footing_seat_pressure")
    q_expected, dq = min(inc, max_p), inc
    # The state each increment starts from (the seated footing, then the last increment held) and
    # the lowest failed target.
    from_q, from_s, from_row = seat, 0.0, None
    n_held, q_failed, ended, go_backs, stop = 0, None, False, 0, "limit"
    for k, r in enumerate(rows):
        q, s = 1e3 * r["pressure_kPa"], 1e-3 * r["settlement_mm"]
        print(f"{r['pressure_kPa']:7.4g} {r['settlement_mm']:8.4f} {int(r['steps']):6d} "
              f"{r['unbalanced_force_ratio']:10.3e} {r['fe_residual_ratio']:9.3e} {r['footing_speed_m_s']:10.3e} "
              f"{r['measured_pressure_kPa']:8.4g}  {int(r['converged'])}")
        where = f"row {k + 1} (q = {r['pressure_kPa']:g} kPa)"
        check(not ended, f"{where}: the loading should have ended with the row before")
        check(abs(q - q_expected) <= 1e-6 * q_expected + 1e-3,
              f"{where}: the schedule's target is {q_expected / 1e3:g} kPa")
        check(int(r["steps"]) % int(check_every) == 0 and r["steps"] <= max_steps,
              f"{where}: {int(r['steps'])} steps is not an equilibrium check (every {check_every:g}, at most "
              f"{max_steps:g})")
        # It started from the held state: its step (the seated footing's for the first rows).
        want_start = from_row["step"] if from_row is not None else rows[0]["step"] - rows[0]["steps"]
        if "start_step" in r:
            check(r["start_step"] == want_start,
                  f"{where}: started from step {int(r['start_step'])}, not the held state's {int(want_start)}")
        ds = s - from_s
        if r["converged"] == 1:
            check(ds >= 0, f"{where}: the settlement {s * 1e3:g} mm is below the held state's {from_s * 1e3:g} mm")
            check(below(r["unbalanced_force_ratio"], tol) and r["unbalanced_force_ratio"] >= 0,
                  f"{where}: held with the unbalanced-force ratio {r['unbalanced_force_ratio']:g}, not < {tol:g}")
            if sheets > 0 and fe_tol > 0:
                check(below(r["fe_residual_ratio"], fe_tol) and r["fe_residual_ratio"] >= 0,
                      f"{where}: held with the FE residual ratio {r['fe_residual_ratio']:g}, not < {fe_tol:g}")
            check(below(r["footing_speed_m_s"], rest),
                  f"{where}: held with the footing at {r['footing_speed_m_s']:g} m/s, not < {rest:g}")
            allowed = p_tol * max(q, inc)
            pressure = r.get("window_pressure_kPa", r["measured_pressure_kPa"])
            check(abs(1e3 * pressure - q) <= allowed * (1 + SLACK) + 1e-3 * q * SLACK,
                  f"{where}: held at a pressure of {pressure:g} kPa over the window, more than "
                  f"{allowed / 1e3:g} kPa from the target")
            if "mechanism_unbalanced_ratio" in r:
                check(below(r["mechanism_unbalanced_ratio"], mech_tol) and r["mechanism_unbalanced_ratio"] >= 0,
                      f"{where}: held with the mechanism's unbalanced-force ratio "
                      f"{r['mechanism_unbalanced_ratio']:g}, not < {mech_tol:g}")
                if sheets > 0:
                    check(below(r["sheet_speed_m_s"], sheet_rest),
                          f"{where}: held with the sheets at {r['sheet_speed_m_s']:g} m/s, not < {sheet_rest:g}")
                check(r["steps"] >= hold * check_every,
                      f"{where}: held after {int(r['steps'])} steps, fewer than {hold} checks in a row")
            # The study's schedule (footing_bracket.cpp).
            first = n_held == 0
            n_held += 1
            if not first and ds > refine * B:
                dq = max(0.5 * dq, min_inc)
            if q_failed is not None:  # bisecting: the bracket's middle, until it is narrow enough
                if q_failed - q <= res * (1 + 1e-9):
                    ended, stop = True, "failure"
                q_next = q + 0.5 * (q_failed - q)
            else:
                q_next = q + dq
                if q < field_p < q_next:
                    q_next = field_p
                q_next = min(q_next, max_p)
            q_expected = q_next
            from_q, from_s, from_row = q, s, r
        else:
            secant = from_s / (from_q - seat) if n_held > 0 and from_q > seat else 0.0
            limit = k_sec * secant * (q - from_q) if rule == "secant" and n_held > 0 else fail_s * B
            by_failure, by_cap = ds > limit * (1 - 1e-3), r["steps"] >= max_steps
            check(by_failure or by_cap,
                  f"{where}: not held, yet it settled only {ds * 1e3:g} mm (failure at {limit * 1e3:.4g} mm) in "
                  f"{int(r['steps'])} of {max_steps:g} steps")
            stop = "failure" if by_failure else "cap"
            print(f"{where}: not held: settled {ds * 1e3:.4g} mm in {int(r['steps'])} steps "
                  f"(failure at {limit * 1e3:.4g} mm, cap {max_steps:g} steps): the {stop} stop")
            q_failed = q if q_failed is None else min(q_failed, q)
            if res > 0 and q_failed - from_q > res * (1 + 1e-9):
                q_expected = from_q + 0.5 * (q_failed - from_q)
                go_backs += 1
            else:
                ended = True
                # With a bracket, the loading ends when it is closed, whichever way its row failed.
                if res > 0:
                    stop = "failure"
    check(a.stop is None or a.stop == stop, f"the loading ended by the {stop} stop, expected the {a.stop} stop")

    results = summary["results"]
    failed = q_failed is not None
    check(results["failure_reached"] == failed, f"summary: failure_reached {results['failure_reached']}, rows say {failed}")
    check(results["increments"] == len(rows), f"summary: {results['increments']} increments, {len(rows)} rows")
    last_held = held[-1]["pressure_kPa"] if held else 0.0
    check(abs(results["bearing_capacity_kPa"] - last_held) <= 1e-6 * max(last_held, 1),
          f"summary: bearing capacity {results['bearing_capacity_kPa']:g} kPa, the last pressure held is {last_held:g}")
    want_bracket = [last_held, 1e-3 * q_failed if failed else None]
    got_bracket = results.get("bearing_capacity_bracket_kPa")
    check(isinstance(got_bracket, list) and len(got_bracket) == 2 and abs(got_bracket[0] - want_bracket[0]) < 1e-9
          and (got_bracket[1] is None if not failed else abs(got_bracket[1] - want_bracket[1]) < 1e-9),
          f"summary: bracket {got_bracket}, the rows say {want_bracket}")
    check(results.get("go_backs") == go_backs, f"summary: {results.get('go_backs')} go-backs, the rows say {go_backs}")
    check(isinstance(results.get("bearing_capacity_definition"), str), "summary: no bearing_capacity_definition")
    if not failed and held:
        check(1e3 * held[-1]["pressure_kPa"] >= max_p * (1 - 1e-9) or 1e-3 * held[-1]["settlement_mm"] >= opt(
            "-footing_max_settlement") * B * (1 - SLACK), "no failure, yet neither limit was reached")

    # Each row's step: the previous row's plus this increment's steps (the next stage begins on
    # the step a row is recorded, whichever state it starts from), and naming the increment's
    # snapshot files.
    for k, r in enumerate(rows):
        where = f"row {k + 1} (q = {r['pressure_kPa']:g} kPa)"
        if k > 0:
            check(r["step"] == rows[k - 1]["step"] + r["steps"],
                  f"{where}: step {int(r['step'])} is not {int(r['steps'])} steps after the previous row's "
                  f"{int(rows[k - 1]['step'])}")
        for kind in ("particles",) + (("geogrid",) if sheets > 0 else ()):
            name = f"{kind}_{int(r['step']):09d}.h5"
            check(os.path.exists(os.path.join(a.out_dir, name)), f"{where}: no {name} for its step")
    # The field file of the increment held at -footing_field_pressure, as summary.json names it.
    at_field = [r for r in held if abs(1e3 * r["pressure_kPa"] - field_p) <= 1e-6 * field_p]
    want_field = f"geogrid_{int(at_field[0]['step']):09d}.h5" if at_field and sheets > 0 else None
    check(results.get("geogrid_fields_at_field_pressure") == want_field,
          f"summary: geogrid_fields_at_field_pressure {results.get('geogrid_fields_at_field_pressure')!r}, "
          f"expected {want_field!r}")
    # The stress state at release: K0 under and beside the footing, positive and finite.
    k0 = results.get("k0_at_release")
    check(isinstance(k0, dict) and all(isinstance(k0.get(k), float) and 0 < k0[k] < 10 for k in ("under", "beside")),
          f"summary: k0_at_release {k0!r} has no finite positive K0 under and beside the footing")
    if sheets > 0:
        _, profiles = read_csv(os.path.join(a.out_dir, "geogrid_profiles.csv"))
        want = [(r["pressure_kPa"], n) for r in held for n in range(sheets)]
        got = [(p["pressure_kPa"], int(p["sheet"])) for p in profiles]
        check(got == want, f"geogrid_profiles.csv rows {got}, expected one per sheet and increment held {want}")
    print(f"{len(rows)} rows, {len(held)} held; bearing capacity {results['bearing_capacity_kPa']:g} kPa, "
          f"failure reached: {results['failure_reached']}")
    return report(failures, a.expect_failure)


def report(failures, expected=None):
    for f in failures:
        print("FAIL:" if expected is None else "failure (expected):", f)
    if expected is not None:
        found = any(expected in f for f in failures)
        print(f"OK: the check failed with '{expected}'" if found else
              f"FAIL: the check did not fail with '{expected}'")
        return 0 if found else 1
    if not failures:
        print("OK: every recorded increment met its tolerances and the schedule")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

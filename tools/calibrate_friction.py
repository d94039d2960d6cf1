#!/usr/bin/env python3
"""Calibrates the grains' friction coefficient: finds the micro friction mu at which the direct-shear
study (fedem -study shear) gives a target peak friction angle at one normal stress.

Usage (from the repository root, as tools/shear_sweep.py):
  tools/calibrate_friction.py --target 41 --sigma 50e3 [--deck inputs/shear-demo.opts]
      [--lo 0.2 --hi 1.2] [--tol 0.5] [--max-runs 8] [--seeds 1] [--out out/calibrate] [--np 2]
      [--fedem PATH] [--mpirun mpirun] [--dry-run] [-- extra fedem options]

The search, on the measured phi_peak(mu) (the mean over the packings with --seeds K > 1):
  1. the bracket: the runs already in --out at this normal stress (the sweep's folder layout,
     OUT/mu{f}_s{sigma kPa}kPa[_seed{k}], so a sweep's runs and a calibration's are shared) with mu
     in [lo, hi]; if they do not bracket the target, mu = lo and mu = hi are run (or reused). A
     target below phi(lo) or above phi(hi) is an error that names the end to move;
  2. regula falsi inside the bracket (Illinois: an end kept twice in a row weighs half as much, and
     less each time more), aiming at the target while both ends are far from it, then just inside
     the tolerance on the far end's side; a bisection after an end was kept four times in a row;
     the new mu at least 2 % of the bracket from its ends; friction to 4 decimals;
  3. stop when both ends of the bracket have phi within --tol degrees of the target, or after
     --max-runs new frictions (each on --seeds packings; reused runs cost nothing), or when the
     bracket is narrower than the friction's resolution (0.0002).
The result: mu interpolated linearly at the target between the bracket's ends, and its uncertainty
  U = (bracket half-width in mu) + (packing scatter in mu),
the scatter (only with --seeds K > 1) being the SD of phi over the packings at the bracket's ends
(their root mean square) divided by the bracket's slope dphi/dmu. With one packing the scatter is not
measured and U is the bracket's half-width alone: the printed output says which.
Writes OUT/calibration.json (the result, its parts and every point) and ends with the line
  calibrated friction: MU ± U (target T deg at sigma S kPa)
Exit status 0 (also when the budget ran out before the tolerance: the output says so), 1 when the
target is outside the bracket or a run failed, 2 for bad arguments.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shear_sweep as sw  # noqa: E402
from plot_shear import DataError, mean_sd  # noqa: E402

TOOL = "calibrate_friction.py"
RESOLUTION = 1e-4  # friction values are rounded to this


class CalibrationError(Exception):
    """The calibration cannot go on: a one-line message."""


def known_points(out, sigma_pa, seeds, lo, hi):
    """{mu: [phi_peak per packing]} of the finished runs in `out` at this normal stress with mu in
    [lo, hi] and every packing of --seeds done."""
    if not os.path.isdir(out):
        return {}
    want = set(sw.seed_list(seeds))
    found = {}
    for name in sorted(os.listdir(out)):
        parsed = sw.parse_case_name(name)
        if not parsed or not os.path.exists(os.path.join(out, name, "summary.json")):
            continue
        mu, s, seed = parsed
        if sw.fmt(s / 1e3) != sw.fmt(sigma_pa / 1e3) or seed not in want:
            continue
        if not (lo - 1e-12 <= mu <= hi + 1e-12):
            continue
        try:
            row = sw.read_run(os.path.join(out, name))
        except DataError:
            continue
        found.setdefault(mu, {})[seed] = row["phi_peak_deg"]
    return {mu: [v[k] for k in sorted(v)] for mu, v in found.items() if set(v) == want}


def _bracket(points, target):
    """The tightest (a, b), a < b, with phi(a) < target <= phi(b) and no point between them; None
    when the points do not bracket the target that way."""
    mus = sorted(points)
    best = None
    for i in range(len(mus) - 1):
        a, b = mus[i], mus[i + 1]
        if points[a][0] < target <= points[b][0]:
            if best is None or b - a < best[1] - best[0]:
                best = (a, b)
    return best


def calibrate(target, lo, hi, evaluate, tol=0.5, max_runs=8, known=None, log=print):
    """The search. evaluate(mu) -> [phi_peak deg per packing] (runs or reuses them); known:
    {mu: [phi per packing]} of runs already done (free). Returns a dict (see calibration.json);
    raises CalibrationError for a target outside [phi(lo), phi(hi)]."""
    if not lo < hi:
        raise CalibrationError(f"--lo {lo:g} must be below --hi {hi:g}")
    points = {}  # mu -> (mean, sd, n, source)
    for mu, phis in (known or {}).items():
        if lo - 1e-12 <= mu <= hi + 1e-12:
            m, sd, n = mean_sd(phis)
            points[mu] = (m, sd, n, "found")
    new = [0]

    def measure(mu, why):
        if mu in points:
            return points[mu]
        if new[0] >= max_runs:
            raise CalibrationError(f"--max-runs {max_runs} is spent before the bracket is known")
        new[0] += 1
        phis = evaluate(mu)
        m, sd, n = mean_sd(phis)
        if n == 0:
            raise CalibrationError(f"friction {sw.fmt(mu)}: no phi_peak measured")
        points[mu] = (m, sd, n, "run")
        log(f"[calibrate] {why}: mu {sw.fmt(mu)}: phi_peak {m:.3f} deg"
            + (f" +- {sd:.3f} (SD of {n})" if n > 1 else ""))
        return points[mu]

    br = _bracket(points, target)
    if br is not None:
        log(f"[calibrate] bracket from the runs found: mu {sw.fmt(br[0])} ({points[br[0]][0]:.3f} deg) "
            f"to {sw.fmt(br[1])} ({points[br[1]][0]:.3f} deg)")
    else:
        p_lo = measure(lo, "bracket, lower end")
        if p_lo[0] >= target:
            raise CalibrationError(
                f"the target {target:g} deg is not above phi_peak at --lo {sw.fmt(lo)} ({p_lo[0]:.2f} deg): "
                "lower --lo")
        p_hi = measure(hi, "bracket, upper end")
        if p_hi[0] < target:
            raise CalibrationError(
                f"the target {target:g} deg is above phi_peak at --hi {sw.fmt(hi)} ({p_hi[0]:.2f} deg): "
                "raise --hi (if phi_peak has levelled off with friction, the target is out of reach "
                "at this normal stress)")
        br = _bracket(points, target)
        if br is None:  # phi(lo) < target <= phi(hi) always brackets somewhere between them
            raise CalibrationError("no bracket found (phi_peak is not ordered in mu?)")
    streak_end, streak = None, 0  # the end kept by the last evaluations, and how many in a row
    reason = "budget"
    while True:
        a, b = br
        pa, pb = points[a][0], points[b][0]
        far_a, far_b = target - pa > tol, pb - target > tol
        if not far_a and not far_b:
            reason = "tolerance"
            break
        if b - a <= 2 * RESOLUTION + 1e-12:
            reason = "resolution"
            break
        if new[0] >= max_runs:
            reason = "budget"
            break
        w = b - a
        # Aim at the target while both ends are far from it, else just inside the tolerance on the
        # far end's side, so that the next point replaces that end.
        aim = target if far_a and far_b else (target - 0.5 * tol if far_a else target + 0.5 * tol)
        ga, gb = pa - aim, pb - aim
        if streak >= 4:
            mu, how = 0.5 * (a + b), "bisection"
        else:
            if streak >= 2:  # Illinois: the end kept again weighs less
                if streak_end == "a":
                    ga *= 0.5 ** (streak - 1)
                else:
                    gb *= 0.5 ** (streak - 1)
            mu = a - ga * w / (gb - ga) if gb > ga else 0.5 * (a + b)
            mu, how = min(max(mu, a + 0.02 * w), b - 0.02 * w), "regula falsi"
        mu = float(sw.fmt(round(mu / RESOLUTION) * RESOLUTION))
        if not a < mu < b:
            mu = float(sw.fmt(round(0.5 * (a + b) / RESOLUTION) * RESOLUTION))
            if not a < mu < b:
                reason = "resolution"
                break
        pm = measure(mu, how)
        kept = "b" if pm[0] < target else "a"
        streak = streak + 1 if kept == streak_end else 1
        streak_end = kept
        br = _bracket(points, target)
    a, b = br
    pa, pb = points[a], points[b]
    slope = (pb[0] - pa[0]) / (b - a)
    mu = a + (target - pa[0]) / slope if slope > 0 else 0.5 * (a + b)
    half = 0.5 * (b - a)
    sds = [p[1] for p in (pa, pb) if math.isfinite(p[1])]
    sd = math.sqrt(sum(s * s for s in sds) / len(sds)) if sds else float("nan")
    scatter = sd / slope if math.isfinite(sd) and slope > 0 else float("nan")
    u = half + (scatter if math.isfinite(scatter) else 0.0)
    return {
        "friction": mu,
        "uncertainty": u,
        "uncertainty_parts": {
            "bracket_half_width": half,
            "packing_scatter": scatter if math.isfinite(scatter) else None,
            "phi_sd_deg": sd if math.isfinite(sd) else None,
            "slope_deg_per_unit_friction": slope,
        },
        "bracket_friction": [a, b],
        "bracket_phi_deg": [pa[0], pb[0]],
        "converged": reason == "tolerance",
        "stopped_by": reason,
        "new_runs": new[0],
        "points": [{"friction": m, "phi_peak_deg": p[0], "phi_sd_deg": p[1] if math.isfinite(p[1]) else None,
                    "packings": p[2], "source": p[3]} for m, p in sorted(points.items())],
    }


def describe(res, target, tol, seeds):
    """The result's lines (what the uncertainty is made of)."""
    a, b = res["bracket_friction"]
    pa, pb = res["bracket_phi_deg"]
    parts = res["uncertainty_parts"]
    why = {"tolerance": f"both ends within {tol:g} deg of the target",
           "budget": "NOT converged: --max-runs spent before both ends were within the tolerance",
           "resolution": "the bracket is at the friction's resolution (0.0002)"}[res["stopped_by"]]
    lines = [f"[calibrate] stopped: {why}; {res['new_runs']} new friction(s) run",
             f"[calibrate] bracket: mu {sw.fmt(a)} to {sw.fmt(b)} (phi_peak {pa:.3f} to {pb:.3f} deg, "
             f"slope {parts['slope_deg_per_unit_friction']:.2f} deg per unit friction); mu interpolated "
             f"linearly at {target:g} deg",
             f"[calibrate] uncertainty = bracket half-width {parts['bracket_half_width']:.4f}"]
    if parts["packing_scatter"] is not None:
        lines[-1] += (f" + packing scatter {parts['packing_scatter']:.4f} (SD of phi over {seeds} packings "
                      f"{parts['phi_sd_deg']:.3f} deg / slope) = {res['uncertainty']:.4f}")
    else:
        lines[-1] += (" (packing scatter not included: one packing; --seeds 3 measures it)"
                      if seeds <= 1 else " (packing scatter not measurable: SD undefined)")
    return lines


def main(argv=None, runner=sw.subprocess_runner, log=print):
    own, extra = sw.split_extra(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0],
                                usage="%(prog)s --target DEG --sigma PA [options] [-- fedem options]")
    p.add_argument("--target", type=float, required=True, help="the peak friction angle to reach (deg)")
    p.add_argument("--sigma", type=float, required=True, help="the normal stress (Pa)")
    p.add_argument("--lo", type=float, default=0.2, help="the bracket's lower friction (default 0.2)")
    p.add_argument("--hi", type=float, default=1.2, help="the bracket's upper friction (default 1.2)")
    p.add_argument("--tol", type=float, default=0.5, help="tolerance on phi_peak (deg, default 0.5)")
    p.add_argument("--max-runs", type=int, default=8, help="most new frictions to run (default 8)")
    p.add_argument("--out", default="out/calibrate", help="the runs' folder (default out/calibrate)")
    sw.common_arguments(p)
    a = p.parse_args(own)
    try:
        if not 0 < a.target < 90:
            raise sw.UsageError(f"--target {a.target:g}: a friction angle in degrees, in (0, 90)")
        if not a.sigma > 0:
            raise sw.UsageError(f"--sigma {a.sigma:g}: must be > 0 (Pa)")
        if not 0 <= a.lo < a.hi:
            raise sw.UsageError(f"--lo {a.lo:g} --hi {a.hi:g}: need 0 <= lo < hi")
        if not a.tol > 0:
            raise sw.UsageError(f"--tol {a.tol:g}: must be > 0 (deg)")
        if a.max_runs < 1:
            raise sw.UsageError(f"--max-runs {a.max_runs}: must be >= 1")
        sw.check_common(a, extra)
        fedem = sw.find_fedem(a.fedem, log=log, dry_run=a.dry_run)
    except sw.UsageError as e:
        print(f"{TOOL}: error: {e}", file=sys.stderr)
        return 2
    if not a.dry_run:
        os.makedirs(a.out, exist_ok=True)

    def make_command(f, g, run_dir, seed):
        return sw.fedem_command(a.mpirun, a.np, fedem, a.deck, f, g, run_dir, a.out, seed, extra)

    class DryRun(Exception):
        pass

    def evaluate(mu):
        phis = []
        for seed in sw.seed_list(a.seeds):
            status, row, msg = sw.run_case(a.out, mu, a.sigma, seed, make_command, runner, a.dry_run, log)
            if status == "todo":
                raise DryRun()
            if row is None:
                raise CalibrationError(f"the run at friction {sw.fmt(mu)}"
                                       + (f", seed {seed}" if seed else "") + f" failed: {msg}")
            phis.append(row["phi_peak_deg"])
        return phis

    known = known_points(a.out, a.sigma, a.seeds, a.lo, a.hi)
    if known:
        log(f"[calibrate] {len(known)} friction(s) already run at {a.sigma / 1e3:g} kPa in {a.out}: "
            + ", ".join(f"{sw.fmt(m)} ({sum(v) / len(v):.2f} deg)" for m, v in sorted(known.items())))
    try:
        res = calibrate(a.target, a.lo, a.hi, evaluate, a.tol, a.max_runs, known, log)
    except DryRun:
        log("[calibrate] dry run: the next run is printed above; nothing was run")
        return 0
    except CalibrationError as e:
        print(f"{TOOL}: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\n{TOOL}: interrupted: the same command resumes (finished runs are reused)", file=sys.stderr)
        return 130
    for line in describe(res, a.target, a.tol, a.seeds):
        log(line)
    doc = {"target_deg": a.target, "sigma_Pa": a.sigma, "tol_deg": a.tol, "lo": a.lo, "hi": a.hi,
           "max_runs": a.max_runs, "seeds": a.seeds, "deck": a.deck, "extra_options": extra, **res}
    if not a.dry_run:
        path = os.path.join(a.out, "calibration.json")
        with open(path + ".tmp", "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
        os.replace(path + ".tmp", path)
        log(f"[calibrate] wrote {path}")
    log(f"calibrated friction: {res['friction']:.4f} ± {res['uncertainty']:.4f} "
        f"(target {a.target:g} deg at sigma {a.sigma / 1e3:g} kPa)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

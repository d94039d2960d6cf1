#!/usr/bin/env python3
"""A sweep of direct-shear runs (fedem -study shear) over the grains' friction and the normal stress,
with the Mohr-Coulomb envelopes of the results.

Usage (from the repository root: the deck's paths, e.g. its -pack_file, are relative to it):
  tools/shear_sweep.py --deck inputs/shear-demo.opts --friction 0,0.2,0.4,0.68,1.0 \\
      --sigma 25e3,50e3,100e3 [--np 2] [--out out/shear-sweep] [--fedem PATH] [--mpirun mpirun] \\
      [--seeds 1] [--dry-run] [-- extra fedem options]

Every (friction, sigma) pair is run in turn (one fedem run at a time) in its own folder
OUT/mu{friction}_s{sigma in kPa}kPa, e.g. OUT/mu0.68_s50kPa, with -dem_friction and
-shear_normal_stress set and its output in fedem.log there. A folder with a summary.json is a
finished run and is reused (its friction and normal stress are checked), so the same command again
resumes an interrupted sweep; an interrupted or failed run leaves no summary.json and is run again.
With --seeds K > 1 every case is run on K packings, seeds 1..K, in folders ..._seed{k}, with
-pack_seed k -pack_file OUT/packing_seed{k}.h5 (the first run of a seed makes its packing, which
takes minutes); the case's numbers are then the mean +- SD over the packings (the scatter the
packing causes). With one seed the runs use the deck's packing (or a -pack_file given after --).

The fedem binary: --fedem, else `fedem` on PATH, else build/src/fedem of this tool's repository; a
binary whose -help lists no -shear_rate (one built before the shear study) is passed over.
With --dry-run nothing is run or written (only `fedem -help` is asked, to pick the binary): the
commands of the runs still to do are printed, and the finished ones are collected, tabulated and
fitted.

Writes, into OUT:
  sweep.csv      a row per finished run: friction, sigma_kPa (the target on the platen), seed (0: the
                 deck's packing), phi_peak_deg, phi_residual_deg, psi_deg (dilation angle at the
                 peak), peak_displacement_mm, particles, wall_seconds; then sigma_n_kPa (the mean of
                 shear.csv's sigma_n: platen plus the grains above the shear plane, the stress the
                 angles are taken against), tau_peak_kPa and tau_residual_kPa (sigma_n tan(phi)),
                 phi_peak_contacts_deg, servo_deviation_max, box_contact_shear_difference,
                 inertial_number_max, run (its folder);
  envelopes.csv  per friction and kind (peak, residual), over the normal stresses: the least-squares
                 line tau = c + sigma_n tan(phi) (c_kPa, phi_deg, their standard errors when there
                 are more points than two, rms_kPa) and the cohesionless one through the origin
                 (phi_origin_deg, rms_origin_kPa); n points, one per run (so every packing counts);
  shear_curves.png, shear_peak_vs_friction.png, shear_envelopes.png (tools/plot_shear.py; needs
                 matplotlib: /usr/bin/python3; without it the tables are still written).
Exit status 0 when every run finished, 1 when one failed (the others are still collected), 2 for
bad arguments. The sweep itself needs only the standard library.
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_shear  # noqa: E402
from plot_shear import DataError  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = "shear_sweep.py"

SWEEP_COLUMNS = ("friction", "sigma_kPa", "seed", "phi_peak_deg", "phi_residual_deg", "psi_deg",
                 "peak_displacement_mm", "particles", "wall_seconds", "sigma_n_kPa", "tau_peak_kPa",
                 "tau_residual_kPa", "phi_peak_contacts_deg", "servo_deviation_max",
                 "box_contact_shear_difference", "inertial_number_max", "run")
ENVELOPE_COLUMNS = ("friction", "kind", "n", "c_kPa", "c_se_kPa", "phi_deg", "phi_se_deg", "rms_kPa",
                    "phi_origin_deg", "rms_origin_kPa")
# Options the tools set on every run: not to be given after --.
OWN_OPTIONS = ("-dem_friction", "-shear_normal_stress", "-out_dir", "-study")
SEED_OPTIONS = ("-pack_seed", "-pack_file")


class UsageError(Exception):
    """Bad arguments: a one-line message, exit status 2."""


# ---- cases and folders ---------------------------------------------------------------------------

def fmt(x):
    """The text a number has in folder names and on fedem's command line (6 significant digits)."""
    return "%.6g" % x


def parse_list(text, name, minimum=None, strict=False):
    """'0,0.2,0.68' -> [0.0, 0.2, 0.68]; a one-line UsageError for an empty list, a non-number, a
    repeat or a value below `minimum` (or at it, with strict)."""
    items = [t.strip() for t in str(text).split(",")]
    if not items or any(t == "" for t in items):
        raise UsageError(f"{name} '{text}': give a comma-separated list of numbers, e.g. 0,0.2,0.68")
    out = []
    for t in items:
        try:
            v = float(t)
        except ValueError:
            raise UsageError(f"{name} '{text}': '{t}' is not a number")
        if not math.isfinite(v):
            raise UsageError(f"{name} '{text}': '{t}' is not finite")
        if minimum is not None and (v < minimum or (strict and v == minimum)):
            raise UsageError(f"{name} '{text}': {t} must be {'>' if strict else '>='} {minimum:g}")
        if any(fmt(v) == fmt(u) for u in out):
            raise UsageError(f"{name} '{text}': {t} is given twice")
        out.append(v)
    return out


def seed_list(seeds):
    """The packing seeds of --seeds K: [0] (the deck's packing) for one, 1..K for more."""
    return [0] if seeds <= 1 else list(range(1, seeds + 1))


def case_name(friction, sigma_pa, seed=0):
    """mu{f}_s{sigma kPa}kPa[_seed{k}]."""
    name = f"mu{fmt(friction)}_s{fmt(sigma_pa / 1e3)}kPa"
    return name + (f"_seed{seed}" if seed else "")


CASE_RE = re.compile(r"^mu([0-9.eE+-]+)_s([0-9.eE+-]+)kPa(?:_seed([0-9]+))?$")


def parse_case_name(name):
    """(friction, sigma_Pa, seed) of a folder name, or None."""
    m = CASE_RE.match(name)
    if not m:
        return None
    try:
        return float(m.group(1)), 1e3 * float(m.group(2)), int(m.group(3) or 0)
    except ValueError:
        return None


def packing_file(out, seed):
    return os.path.join(os.path.abspath(out), f"packing_seed{seed}.h5")


def check_extra(extra, seeds):
    """The options after --: none of those the tools set themselves."""
    own = OWN_OPTIONS + (SEED_OPTIONS if seeds > 1 else ())
    for o in extra:
        if o in own:
            why = ("--seeds > 1 sets it per packing" if o in SEED_OPTIONS else "the tool sets it per run")
            raise UsageError(f"'{o}' after --: {why}")


def fedem_command(mpirun, np, fedem, deck, friction, sigma_pa, run_dir, out, seed, extra):
    cmd = [mpirun, "-np", str(np), fedem, deck, "-dem_friction", fmt(friction),
           "-shear_normal_stress", "%.10g" % sigma_pa, "-out_dir", os.path.abspath(run_dir)]
    if seed:
        cmd += ["-pack_seed", str(seed), "-pack_file", packing_file(out, seed)]
    return cmd + list(extra)


# ---- the fedem binary ----------------------------------------------------------------------------

def has_shear_study(fedem):
    """Whether this binary's -help lists -shear_rate."""
    try:
        r = subprocess.run([fedem, "-help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=120, env=run_environment())
    except (OSError, subprocess.TimeoutExpired):
        return False
    return "-shear_rate" in r.stdout


def find_fedem(explicit=None, probe=True, log=print, dry_run=False):
    """--fedem, else fedem on PATH, else build/src/fedem next to the tool's repository; with probe,
    one that lacks the shear study is passed over (an explicit one is an error). A dry run without
    any gets the name 'fedem' (its commands are only printed)."""
    if explicit:
        path = shutil.which(explicit) or (explicit if os.path.isfile(explicit) else None)
        if not path:
            raise UsageError(f"--fedem {explicit}: no such program")
        if probe and not has_shear_study(path):
            raise UsageError(f"--fedem {path}: its -help lists no -shear_rate (a fedem without the shear study)")
        return os.path.abspath(path) if os.sep in path else path
    candidates = []
    on_path = shutil.which("fedem")
    if on_path:
        candidates.append(on_path)
    built = os.path.join(REPO, "build", "src", "fedem")
    if os.path.isfile(built) and os.access(built, os.X_OK):
        candidates.append(built)
    for c in candidates:
        if not probe or has_shear_study(c):
            return c
        log(f"[sweep] passing over {c}: its -help lists no -shear_rate (built before the shear study)")
    if dry_run or (not probe and not candidates):
        log("[sweep] no fedem with the shear study found: the commands name 'fedem'")
        return "fedem"
    raise UsageError("no fedem with the shear study: give --fedem PATH (looked on PATH and at "
                     f"{built})")


def run_environment():
    env = dict(os.environ)
    if hasattr(os, "geteuid") and os.geteuid() == 0:  # Open MPI refuses root without these
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def subprocess_runner(cmd, run_dir, log_path):
    """Runs one fedem run; its output goes to log_path. Returns the exit status."""
    with open(log_path, "w") as log:
        log.write("# " + " ".join(cmd) + "\n")
        log.flush()
        return subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, env=run_environment())


# ---- one run -------------------------------------------------------------------------------------

def read_run(run_dir):
    """A finished run's row of sweep.csv (a dict) from its summary.json and shear.csv."""
    doc, res = plot_shear.read_summary(run_dir)
    need = ("peak_friction_angle_deg", "residual_friction_angle_deg", "friction", "normal_stress_Pa")
    missing = [k for k in need if not isinstance(res.get(k), (int, float))]
    if missing:
        raise DataError(f"{run_dir}/summary.json: no {', '.join(missing)} (not a shear run?)")
    name = os.path.basename(os.path.normpath(run_dir))
    parsed = parse_case_name(name)
    sigma_nominal = float(res["normal_stress_Pa"]) / 1e3
    csv_path = os.path.join(run_dir, "shear.csv")
    if os.path.exists(csv_path):
        cols = plot_shear.read_shear_csv(csv_path)
        sn = [v for v in cols["sigma_n_kPa"] if math.isfinite(v)]
        sigma_n = sum(sn) / len(sn) if sn else sigma_nominal
    else:
        sigma_n = sigma_nominal
    phi_p, phi_r = float(res["peak_friction_angle_deg"]), float(res["residual_friction_angle_deg"])

    def get(k):
        v = res.get(k)
        return float(v) if isinstance(v, (int, float)) else float("nan")

    wall = plot_shear.wall_seconds(doc)
    return {
        "friction": float(res["friction"]),
        "sigma_kPa": sigma_nominal,
        "seed": parsed[2] if parsed else 0,
        "phi_peak_deg": phi_p,
        "phi_residual_deg": phi_r,
        "psi_deg": get("dilation_angle_deg"),
        "peak_displacement_mm": get("peak_shear_displacement_mm"),
        "particles": int(res["particles"]) if isinstance(res.get("particles"), (int, float)) else float("nan"),
        "wall_seconds": wall if wall is not None else float("nan"),
        "sigma_n_kPa": sigma_n,
        "tau_peak_kPa": sigma_n * math.tan(math.radians(phi_p)),
        "tau_residual_kPa": sigma_n * math.tan(math.radians(phi_r)),
        "phi_peak_contacts_deg": get("peak_friction_angle_contacts_deg"),
        "servo_deviation_max": get("servo_deviation_max"),
        "box_contact_shear_difference": get("box_contact_shear_difference"),
        "inertial_number_max": get("inertial_number_max"),
        "run": name,
    }


def check_run(row, friction, sigma_pa, run_dir):
    """A reused run must be the case its folder names."""
    if fmt(row["friction"]) != fmt(friction) or abs(row["sigma_kPa"] * 1e3 - sigma_pa) > 1e-6 * sigma_pa:
        raise DataError(f"{run_dir} holds a run at friction {row['friction']:g} and {row['sigma_kPa']:g} kPa, "
                        f"not {fmt(friction)} and {sigma_pa / 1e3:g} kPa: move it away")


def run_case(out, friction, sigma_pa, seed, make_command, runner=subprocess_runner, dry_run=False,
             log=print, tag=""):
    """One case: reused if its folder holds a summary.json, else run (unless dry_run). Returns
    (status, row or None, message); status is 'reused', 'ran', 'todo' (dry run) or 'failed'."""
    run_dir = os.path.join(out, case_name(friction, sigma_pa, seed))
    label = f"{tag}mu {fmt(friction)}, {sigma_pa / 1e3:g} kPa" + (f", seed {seed}" if seed else "")
    if os.path.exists(os.path.join(run_dir, "summary.json")):
        try:
            row = read_run(run_dir)
            check_run(row, friction, sigma_pa, run_dir)
        except DataError as e:
            log(f"[sweep] {label}: FAILED: {e}")
            return "failed", None, str(e)
        log(f"[sweep] {label}: done before ({run_dir})")
        return "reused", row, ""
    cmd = make_command(friction, sigma_pa, run_dir, seed)
    if dry_run:
        log(f"[sweep] {label}: would run: {' '.join(cmd)}")
        return "todo", None, ""
    os.makedirs(run_dir, exist_ok=True)
    log_path = os.path.join(run_dir, "fedem.log")
    log(f"[sweep] {label}: running (log {log_path})")
    sys.stdout.flush()
    t0 = time.time()
    rc = runner(cmd, run_dir, log_path)
    dt = time.time() - t0
    if rc != 0 or not os.path.exists(os.path.join(run_dir, "summary.json")):
        why = f"exit status {rc}" if rc != 0 else "no summary.json"
        last = last_error_line(log_path)
        msg = f"{why} after {dt:.0f} s" + (f": {last}" if last else "") + f" (see {log_path})"
        log(f"[sweep] {label}: FAILED: {msg}")
        return "failed", None, msg
    try:
        row = read_run(run_dir)
        check_run(row, friction, sigma_pa, run_dir)
    except DataError as e:
        log(f"[sweep] {label}: FAILED: {e}")
        return "failed", None, str(e)
    if not math.isfinite(row["wall_seconds"]):
        row["wall_seconds"] = dt
    log(f"[sweep] {label}: done in {dt:.0f} s: phi_peak {row['phi_peak_deg']:.2f} deg, "
        f"residual {row['phi_residual_deg']:.2f} deg, dilation {row['psi_deg']:.2f} deg")
    return "ran", row, ""


def last_error_line(log_path):
    try:
        with open(log_path, errors="replace") as f:
            lines = [ln.strip() for ln in f if ln.strip()]
    except OSError:
        return ""
    for ln in reversed(lines):
        if "fedem:" in ln or "rror" in ln:
            return ln[:300]
    return lines[-1][:300] if lines else ""


# ---- the fits ------------------------------------------------------------------------------------

def fit_line(xs, ys):
    """Least squares y = c + m x: (c, m, se_c, se_m, rms); None for c, m when the xs do not span
    (fewer than two distinct values); the standard errors are nan with two points or fewer."""
    n = len(xs)
    nan = float("nan")
    if n < 2 or max(xs) - min(xs) <= 1e-12 * max(abs(v) for v in xs):
        return None, None, nan, nan, nan
    xm, ym = sum(xs) / n, sum(ys) / n
    sxx = sum((x - xm) ** 2 for x in xs)
    sxy = sum((x - xm) * (y - ym) for x, y in zip(xs, ys))
    m = sxy / sxx
    c = ym - m * xm
    ssr = sum((y - c - m * x) ** 2 for x, y in zip(xs, ys))
    rms = math.sqrt(ssr / n)
    if n > 2:
        s2 = ssr / (n - 2)
        se_m = math.sqrt(s2 / sxx)
        se_c = math.sqrt(s2 * (1.0 / n + xm * xm / sxx))
    else:
        se_m = se_c = nan
    return c, m, se_c, se_m, rms


def fit_origin(xs, ys):
    """Least squares y = m x: (m, rms); None without a point off the origin."""
    sxx = sum(x * x for x in xs)
    if not xs or sxx <= 0:
        return None, float("nan")
    m = sum(x * y for x, y in zip(xs, ys)) / sxx
    return m, math.sqrt(sum((y - m * x) ** 2 for x, y in zip(xs, ys)) / len(xs))


def mohr_coulomb(sigmas, taus):
    """The envelope of points (sigma_n, tau) in kPa: a dict with c_kPa, phi_deg, c_se_kPa,
    phi_se_deg, rms_kPa (the line; nan without two distinct stresses), phi_origin_deg and
    rms_origin_kPa (the cohesionless line), n."""
    nan = float("nan")
    c, m, se_c, se_m, rms = fit_line(sigmas, taus)
    m0, rms0 = fit_origin(sigmas, taus)
    return {
        "n": len(sigmas),
        "c_kPa": c if c is not None else nan,
        "c_se_kPa": se_c,
        "phi_deg": math.degrees(math.atan(m)) if m is not None else nan,
        # d phi = d(tan phi) / (1 + tan^2 phi)
        "phi_se_deg": math.degrees(se_m / (1 + m * m)) if m is not None else nan,
        "rms_kPa": rms,
        "phi_origin_deg": math.degrees(math.atan(m0)) if m0 is not None else nan,
        "rms_origin_kPa": rms0,
    }


def envelopes(rows):
    """envelopes.csv's rows: per friction, peak and residual, over every run of that friction."""
    out = []
    for mu in sorted({r["friction"] for r in rows}):
        rs = [r for r in rows if r["friction"] == mu]
        for kind, col in (("peak", "tau_peak_kPa"), ("residual", "tau_residual_kPa")):
            e = mohr_coulomb([r["sigma_n_kPa"] for r in rs], [r[col] for r in rs])
            out.append({"friction": mu, "kind": kind, **e})
    return out


# ---- tables --------------------------------------------------------------------------------------

def _cell(v):
    if isinstance(v, float):
        return "" if not math.isfinite(v) else "%.12g" % v
    return str(v)


def write_csv(path, columns, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c, "")) for c in columns])
    os.replace(tmp, path)


def _f(v, spec):
    return format(v, spec) if isinstance(v, (int, float)) and math.isfinite(v) else "-"


def format_runs(rows):
    lines = [f"{'friction':>8} {'sigma_kPa':>9} {'seed':>4} {'phi_peak':>8} {'phi_res':>7} {'psi':>6} "
             f"{'d_peak_mm':>9} {'particles':>9} {'wall_s':>7}"]
    for r in sorted(rows, key=lambda r: (r["friction"], r["sigma_kPa"], r["seed"])):
        lines.append(f"{fmt(r['friction']):>8} {fmt(r['sigma_kPa']):>9} {r['seed']:>4} "
                     f"{_f(r['phi_peak_deg'], '.2f'):>8} {_f(r['phi_residual_deg'], '.2f'):>7} "
                     f"{_f(r['psi_deg'], '.2f'):>6} {_f(r['peak_displacement_mm'], '.3f'):>9} "
                     f"{_f(r['particles'], 'd') if isinstance(r['particles'], int) else '-':>9} "
                     f"{_f(r['wall_seconds'], '.0f'):>7}")
    return "\n".join(lines)


def format_case_stats(rows):
    """Mean +- SD over the packings per case (angles in degrees)."""
    keys = (("phi_peak_deg", "phi_peak"), ("phi_residual_deg", "phi_res"), ("psi_deg", "psi"))
    stats = {k: plot_shear.case_stats(rows, k) for k, _ in keys}
    lines = [f"{'friction':>8} {'sigma_kPa':>9} {'n':>2} " + " ".join(f"{h:>15}" for _, h in keys)]
    for case in stats["phi_peak_deg"]:
        cells = []
        for k, _ in keys:
            m, sd, n = stats[k][case]
            cells.append(f"{_f(m, '.2f')} +- {_f(sd, '.2f')}")
        lines.append(f"{fmt(case[0]):>8} {fmt(case[1]):>9} {stats['phi_peak_deg'][case][2]:>2} "
                     + " ".join(f"{c:>15}" for c in cells))
    return "\n".join(lines)


def format_envelopes(envs):
    lines = []
    for e in envs:
        head = f"friction {fmt(e['friction'])} {e['kind']:<8} ({e['n']} run{'s' if e['n'] != 1 else ''}): "
        if math.isfinite(e["phi_deg"]):
            se = (f" (SE c {e['c_se_kPa']:.2f} kPa, phi {e['phi_se_deg']:.2f} deg)"
                  if math.isfinite(e["phi_se_deg"]) else "")
            c = e["c_kPa"] if abs(e["c_kPa"]) >= 5e-3 else 0.0  # not -0.00
            line = (f"tau = {c:.2f} kPa + sigma tan({e['phi_deg']:.2f} deg), "
                    f"rms {e['rms_kPa']:.2f} kPa{se}; ")
        else:
            line = "one normal stress: no c fitted; "
        line += f"through the origin phi = {_f(e['phi_origin_deg'], '.2f')} deg, rms {_f(e['rms_origin_kPa'], '.2f')} kPa"
        lines.append(head + line)
    return "\n".join(lines)


# ---- the sweep -----------------------------------------------------------------------------------

def split_extra(argv):
    """(the tool's arguments, the fedem options after --)."""
    argv = list(argv)
    if "--" in argv:
        k = argv.index("--")
        return argv[:k], argv[k + 1:]
    return argv, []


def common_arguments(p):
    p.add_argument("--deck", default="inputs/shear-demo.opts", help="the fedem options file")
    p.add_argument("--np", type=int, default=2, help="MPI ranks per run (default 2)")
    p.add_argument("--fedem", help="the fedem binary (default: fedem on PATH, else build/src/fedem)")
    p.add_argument("--mpirun", default="mpirun", help="the MPI launcher (default mpirun)")
    p.add_argument("--seeds", type=int, default=1,
                   help="packings per case (default 1: the deck's; K > 1: seeds 1..K of their own)")
    p.add_argument("--dry-run", action="store_true", help="print the runs to do; run and write nothing")


def check_common(a, extra):
    if a.np < 1:
        raise UsageError(f"--np {a.np}: must be >= 1")
    if a.seeds < 1:
        raise UsageError(f"--seeds {a.seeds}: must be >= 1")
    if not os.path.isfile(a.deck):
        raise UsageError(f"--deck {a.deck}: no such file (run from the repository root?)")
    check_extra(extra, a.seeds)


def sweep(out, frictions, sigmas, seeds, make_command, runner=subprocess_runner, dry_run=False, log=print):
    """Every case in turn (seed by seed, so that each packing is made once, by the seed's first run).
    Returns (rows of the finished runs, failures [(case name, message)], number still to run)."""
    rows, failures, todo = [], [], 0
    cases = [(s, f, g) for s in seed_list(seeds) for f in frictions for g in sigmas]
    for k, (seed, f, g) in enumerate(cases, start=1):
        status, row, msg = run_case(out, f, g, seed, make_command, runner, dry_run, log,
                                    tag=f"[{k}/{len(cases)}] ")
        if row is not None:
            rows.append(row)
        elif status == "failed":
            failures.append((case_name(f, g, seed), msg))
        else:
            todo += 1
    return rows, failures, todo


def report(out, rows, write=True, figures=True, log=print):
    """The table, the per-case statistics, the envelopes; sweep.csv, envelopes.csv and the figures
    unless write is false. Returns the envelopes."""
    if not rows:
        log("[sweep] no finished run to collect")
        return []
    log("\nRuns (angles in degrees; psi: dilation angle at the peak):")
    log(format_runs(rows))
    if any(r["seed"] for r in rows):
        log("\nPer case, mean +- SD over the packings:")
        log(format_case_stats(rows))
    envs = envelopes(rows)
    log("\nMohr-Coulomb envelopes over sigma_n (tau = sigma_n tan(phi) of each run):")
    log(format_envelopes(envs))
    if not write:
        return envs
    order = sorted(rows, key=lambda r: (r["friction"], r["sigma_kPa"], r["seed"]))
    write_csv(os.path.join(out, "sweep.csv"), SWEEP_COLUMNS, order)
    write_csv(os.path.join(out, "envelopes.csv"), ENVELOPE_COLUMNS, envs)
    log(f"\nwrote {os.path.join(out, 'sweep.csv')}, {os.path.join(out, 'envelopes.csv')}")
    if figures:
        try:
            for png in plot_shear.plot_sweep(out):
                log(f"wrote {png}")
        except DataError as e:
            log(f"[sweep] figures not drawn: {e} (then: /usr/bin/python3 tools/plot_shear.py --sweep {out})")
    return envs


def main(argv=None, runner=subprocess_runner, log=print):
    own, extra = split_extra(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog=TOOL, description=__doc__.split("\n\n")[0],
                                usage="%(prog)s --friction LIST --sigma LIST [options] [-- fedem options]")
    p.add_argument("--friction", required=True, help="grain friction coefficients, e.g. 0,0.2,0.4,0.68,1.0")
    p.add_argument("--sigma", required=True, help="normal stresses (Pa), e.g. 25e3,50e3,100e3")
    p.add_argument("--out", default="out/shear-sweep", help="the sweep's folder (default out/shear-sweep)")
    common_arguments(p)
    a = p.parse_args(own)
    try:
        frictions = parse_list(a.friction, "--friction", minimum=0)
        sigmas = parse_list(a.sigma, "--sigma", minimum=0, strict=True)
        check_common(a, extra)
        fedem = find_fedem(a.fedem, log=log, dry_run=a.dry_run)
    except UsageError as e:
        print(f"{TOOL}: error: {e}", file=sys.stderr)
        return 2
    if not a.dry_run:
        os.makedirs(a.out, exist_ok=True)
    log(f"[sweep] {len(frictions)} friction(s) x {len(sigmas)} normal stress(es) x {a.seeds} packing(s) "
        f"into {a.out}, fedem {fedem}")

    def make_command(f, g, run_dir, seed):
        return fedem_command(a.mpirun, a.np, fedem, a.deck, f, g, run_dir, a.out, seed, extra)

    try:
        rows, failures, todo = sweep(a.out, frictions, sigmas, a.seeds, make_command, runner, a.dry_run, log)
    except KeyboardInterrupt:
        print(f"\n{TOOL}: interrupted: the same command resumes the sweep", file=sys.stderr)
        return 130
    report(a.out, rows, write=not a.dry_run, log=log)
    if todo:
        log(f"\n[sweep] dry run: {todo} run(s) still to do")
    if failures:
        for name, msg in failures:
            print(f"{TOOL}: error: {name}: {msg}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

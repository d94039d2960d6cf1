#!/usr/bin/env python3
"""The footing study over an ensemble of packings: mean, spread and 95 % intervals of the bearing
capacity, of the pressure at fixed settlement and of the bearing capacity ratios.

Usage (from the repository root: the deck's paths are relative to its folder):
  tools/footing_ensemble.py [--deck inputs/footing-demo.opts] [--seeds 5] [--sheets 0,1,2] [--np 2]
      [--out out/footing-ensemble] [--pack-young PA] [--ratios 0.02,0.05,0.1,0.15] [--fedem PATH]
      [--mpirun mpirun] [--dry-run] [-- extra fedem options]

For every seed k (1..K) and number of sheets N the deck is run in OUT/N{N}_seed{k} with
-fe_grid_layers N -pack_seed k -pack_file OUT/packs/seed{k}-N{N}.h5 -footing_make_packing true:
the first run of a seed and N packs its sample (kept, so a rerun only loads), then loads it.
--pack-young packs with softer contacts (-pack_young; README: the same sample in a fraction of
the steps). A folder with a summary.json is a finished run and is reused, so the same command
again resumes an interrupted ensemble; a failed run leaves none and is run again. --dry-run prints
the runs still to do and collects the finished ones.

The pressure q at each s/B is read as tools/footing_compare.py reads it (the held curve, then the
settlement-controlled tail). Per N: mean, SD and the 95 % interval of the mean (Student's t) of
q_u and of each q(s/B), over the runs that reached it. The ratios BCR = q_N / q_0 are taken seed by
seed (N and N = 0 of the same seed), and so is the difference N = 2 against N = 1; an interval
that lies above 1 (or above 0) answers "yes" with 95 % confidence, one that holds 1 (0) says the
ensemble does not resolve it.

Writes into OUT: ensemble.csv (a row per run), ensemble_stats.csv (per quantity and N: n, mean,
SD, lo95, hi95), and ensemble_curves.png (each N's mean curve with a +- SD band; needs
matplotlib, /usr/bin/python3). Exit status 0 when every run finished, 1 when one failed, 2 for
bad arguments.
"""
import argparse
import csv
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import footing_compare  # noqa: E402
from shear_sweep import last_error_line, subprocess_runner  # noqa: E402

# Student's t, two-sided 95 % (0.975 quantile), for 1..30 degrees of freedom; 1.96 beyond.
T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042)


def t975(df):
    return T975[df - 1] if 1 <= df <= len(T975) else 1.96


def stats(values):
    """(n, mean, SD, lo95, hi95) of the finite values; None entries when fewer than 2."""
    v = [x for x in values if x is not None and math.isfinite(x)]
    n = len(v)
    if n == 0:
        return n, None, None, None, None
    mean = sum(v) / n
    if n < 2:
        return n, mean, None, None, None
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (n - 1))
    half = t975(n - 1) * sd / math.sqrt(n)
    return n, mean, sd, mean - half, mean + half


def run_name(sheets, seed):
    return f"N{sheets}_seed{seed}"


def command(a, sheets, seed, run_dir, extra):
    cmd = [a.mpirun, "-np", str(a.np), a.fedem, a.deck, "-fe_grid_layers", str(sheets), "-pack_seed", str(seed),
           "-pack_file", os.path.abspath(os.path.join(a.out, "packs", f"seed{seed}-N{sheets}.h5")),
           "-footing_make_packing", "true", "-out_dir", os.path.abspath(run_dir)]
    if a.pack_young:
        cmd += ["-pack_young", a.pack_young]
    return cmd + list(extra)


def collect(run_dir, ratios):
    r = footing_compare.read_run(run_dir)
    row = {"run": os.path.basename(run_dir), "sheets": r["sheets"], "q_u": r["ultimate"]}
    for x in ratios:
        row[f"q({x:g})"] = footing_compare.pressure_at(r["points"], x)
    return row, r["points"]


def quantities(ratios):
    return [f"q({x:g})" for x in ratios] + ["q_u"]


def summarise(rows, ratios, sheets):
    """[(quantity, N or comparison, stats)]: q per N, BCR per N > 0 (paired by seed), N2 - N1."""
    by = {(r["sheets"], r["seed"]): r for r in rows}
    seeds = sorted({r["seed"] for r in rows})
    out = []
    for q in quantities(ratios):
        for n in sheets:
            out.append((q, f"N={n}", stats([by[(n, s)][q] for s in seeds if (n, s) in by])))
        for n in sheets:
            if n == 0 or 0 not in sheets:
                continue
            pairs = [by[(n, s)][q] / by[(0, s)][q] for s in seeds
                     if (n, s) in by and (0, s) in by and by[(n, s)][q] and by[(0, s)][q]]
            out.append((q, f"BCR N={n}", stats(pairs)))
        if 1 in sheets and 2 in sheets:
            diffs = [by[(2, s)][q] - by[(1, s)][q] for s in seeds
                     if (1, s) in by and (2, s) in by and by[(2, s)][q] is not None and by[(1, s)][q] is not None]
            out.append((q, "N=2 - N=1", stats(diffs)))
    return out


def verdict(kind, st):
    n, mean, sd, lo, hi = st
    if lo is None:
        return "too few runs"
    level = 1.0 if kind.startswith("BCR") else 0.0
    if lo > level:
        return "yes (95 %)"
    if hi < level:
        return "no: the reverse (95 %)"
    return "not resolved"


def fmt(v, spec=".4g"):
    return "-" if v is None else format(v, spec)


def curves_figure(path, curves, sheets):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("[ensemble] no matplotlib: no figure (use /usr/bin/python3)")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for n in sheets:
        runs = [pts for (m, _), pts in curves.items() if m == n]
        if not runs:
            continue
        top = max(max(s for s, _ in pts) for pts in runs)
        grid = [top * k / 60 for k in range(61)]
        mean, lo, hi, xs = [], [], [], []
        for x in grid:
            v = [footing_compare.pressure_at(pts, x) for pts in runs]
            v = [q for q in v if q is not None]
            if len(v) < max(2, len(runs) // 2 + 1):  # the band where most runs got
                continue
            _, m, sd, _, _ = stats(v)
            xs.append(x)
            mean.append(m)
            lo.append(m - (sd or 0))
            hi.append(m + (sd or 0))
        line, = ax.plot(mean, xs, label=f"N = {n} ({len(runs)} packings)")
        ax.fill_betweenx(xs, lo, hi, color=line.get_color(), alpha=0.25)
    ax.invert_yaxis()
    ax.set_xlabel("footing pressure q (kPa)")
    ax.set_ylabel("settlement s / B")
    ax.legend()
    ax.set_title("mean curve and +- 1 SD over packings")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"[ensemble] {path}")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    extra = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--deck", default="inputs/footing-demo.opts")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--sheets", default="0,1,2")
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--out", default="out/footing-ensemble")
    p.add_argument("--pack-young", help="-pack_young for the packings (Pa)")
    p.add_argument("--ratios", default="0.02,0.05,0.1,0.15")
    p.add_argument("--fedem", default=None)
    p.add_argument("--mpirun", default="mpirun")
    p.add_argument("--dry-run", action="store_true")
    a = p.parse_args(argv)
    try:
        sheets = [int(x) for x in a.sheets.split(",") if x]
        ratios = [float(x) for x in a.ratios.split(",") if x]
    except ValueError:
        print("footing_ensemble.py: --sheets and --ratios are lists of numbers separated by commas", file=sys.stderr)
        return 2
    if a.seeds < 1 or not sheets or any(n < 0 for n in sheets) or a.np < 1:
        print("footing_ensemble.py: --seeds and --np must be >= 1, --sheets a list of counts >= 0", file=sys.stderr)
        return 2
    if not a.dry_run and not os.path.isfile(a.deck):
        print(f"footing_ensemble.py: --deck {a.deck}: no such file", file=sys.stderr)
        return 2
    a.fedem = a.fedem or footing_compare_fedem()
    rows, curves, failed = [], {}, 0
    for seed in range(1, a.seeds + 1):
        for n in sheets:
            run_dir = os.path.join(a.out, run_name(n, seed))
            label = f"N = {n}, seed {seed}"
            if not os.path.exists(os.path.join(run_dir, "summary.json")):
                cmd = command(a, n, seed, run_dir, extra)
                if a.dry_run:
                    print(f"[ensemble] {label}: would run: {' '.join(cmd)}")
                    continue
                os.makedirs(os.path.join(a.out, "packs"), exist_ok=True)
                os.makedirs(run_dir, exist_ok=True)
                log = os.path.join(run_dir, "fedem.log")
                print(f"[ensemble] {label}: running (log {log})", flush=True)
                t0 = time.time()
                rc = subprocess_runner(cmd, run_dir, log)
                if rc != 0 or not os.path.exists(os.path.join(run_dir, "summary.json")):
                    print(f"[ensemble] {label}: FAILED after {time.time() - t0:.0f} s: {last_error_line(log)}")
                    failed += 1
                    continue
                print(f"[ensemble] {label}: done in {time.time() - t0:.0f} s")
            row, points = collect(run_dir, ratios)
            if row["sheets"] != n:
                print(f"[ensemble] {run_dir} holds a run with {row['sheets']} sheets, not {n}: move it away")
                failed += 1
                continue
            row["seed"] = seed
            rows.append(row)
            curves[(n, seed)] = points
    if rows:
        os.makedirs(a.out, exist_ok=True)
        cols = ["run", "sheets", "seed"] + quantities(ratios)
        with open(os.path.join(a.out, "ensemble.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            w.writerows([["" if r[c] is None else r[c] for c in cols] for r in rows])
        table = summarise(rows, ratios, sheets)
        with open(os.path.join(a.out, "ensemble_stats.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["quantity", "of", "n", "mean", "sd", "lo95", "hi95", "verdict"])
            for q, of, st in table:
                w.writerow([q, of] + ["" if v is None else v for v in st] +
                           [verdict(of, st) if of.startswith(("BCR", "N=2 -")) else ""])
        print(f"{'quantity':>10} {'of':>10} {'n':>3} {'mean':>9} {'SD':>8} {'95 % interval':>19}  answer")
        for q, of, st in table:
            n, mean, sd, lo, hi = st
            ans = verdict(of, st) if of.startswith(("BCR", "N=2 -")) else ""
            print(f"{q:>10} {of:>10} {n:3d} {fmt(mean):>9} {fmt(sd):>8} "
                  f"{'[' + fmt(lo) + ', ' + fmt(hi) + ']':>19}  {ans}")
        curves_figure(os.path.join(a.out, "ensemble_curves.png"), curves, sheets)
    return 1 if failed else 0


def footing_compare_fedem():
    """fedem on PATH, else build/src/fedem of this repository."""
    import shutil
    found = shutil.which("fedem")
    if found:
        return found
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "src", "fedem")


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Figures of direct-shear runs (fedem -study shear) and of a sweep of them (tools/shear_sweep.py).

  shear_curves.png            tau/sigma_n and the platen's rise against the shear displacement, one
                              line per run (labelled by friction, normal stress and packing seed),
                              the peak the run's summary reports marked on each;
  with --sweep OUT (a folder shear_sweep.py wrote; its sweep.csv and envelopes.csv):
  shear_peak_vs_friction.png  the peak and residual friction angles against the grains' friction
                              coefficient mu = tan(phi_micro), one line per normal stress (mean and,
                              with several packings, +- 1 SD over them), the line phi = phi_micro
                              for reference;
  shear_envelopes.png         tau_peak (and tau_residual) against sigma_n per friction, with the
                              fitted Mohr-Coulomb lines tau = c + sigma tan(phi) (solid) and
                              through the origin (dotted);
  with --band RUN_DIR:
  shear_band.png              the run's last particle snapshot in a slice through the middle of the
                              box (|y - y_mid| < 2 mean diameters): each grain's displacement along x
                              and its rotation about y since the shearing began (the shear band).

Usage:
  /usr/bin/python3 tools/plot_shear.py RUN_DIR [RUN_DIR ...] [--out FIG_DIR]
  /usr/bin/python3 tools/plot_shear.py --sweep OUT [RUN_DIR ...] [--out FIG_DIR]
  /usr/bin/python3 tools/plot_shear.py --band RUN_DIR [--out FIG_DIR]
RUN_DIR holds a run's shear.csv and summary.json. With --sweep and no RUN_DIR the curves are those
of every run sweep.csv lists. FIG_DIR defaults to OUT with --sweep, else to the first RUN_DIR.
Needs matplotlib and numpy (Debian's /usr/bin/python3 has them); the Agg backend, no display.

The reading and grouping functions (read_summary, read_shear_csv, read_sweep_csv, case_stats) need
only the standard library; shear_sweep.py and calibrate_friction.py import them.
"""
import argparse
import csv
import json
import math
import os
import sys

SHEAR_COLUMNS = ("step", "time_s", "shear_displacement_mm", "tau_box_kPa", "tau_fixed_kPa",
                 "tau_contacts_kPa", "sigma_platen_kPa", "sigma_contacts_kPa", "sigma_n_kPa",
                 "tau_over_sigma", "platen_rise_mm", "unbalanced_force_ratio", "inertial_number")


class DataError(Exception):
    """A run folder or table that cannot be read; the message is one line naming the file."""


# ---- reading (standard library only) -------------------------------------------------------------

def read_summary(run_dir):
    """The whole summary.json of a run and its results: (document, results). fedem keeps the
    study's numbers under "results" and the timings under "wall_seconds"; a flat document (every key
    at the top) is accepted too."""
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise DataError(f"{path}: no such file (the run did not finish)")
    except (OSError, ValueError) as e:
        raise DataError(f"{path}: cannot read it as JSON ({e})")
    if not isinstance(doc, dict):
        raise DataError(f"{path}: not a JSON object")
    results = doc.get("results", doc)
    if not isinstance(results, dict):
        raise DataError(f"{path}: \"results\" is not an object")
    return doc, results


def wall_seconds(doc):
    """The run's total wall time from its summary (None if it has none)."""
    for key in ("wall_seconds", "phases"):
        t = doc.get(key)
        if isinstance(t, dict) and isinstance(t.get("total"), (int, float)):
            return float(t["total"])
    return None


def read_shear_csv(path):
    """shear.csv as {column: [float, ...]}; '#' lines are comments, the first other line the header."""
    try:
        with open(path) as f:
            lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    except FileNotFoundError:
        raise DataError(f"{path}: no such file")
    except OSError as e:
        raise DataError(f"{path}: {e.strerror}")
    if not lines:
        raise DataError(f"{path}: no header line")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in ("shear_displacement_mm", "tau_over_sigma", "platen_rise_mm", "sigma_n_kPa")
               if c not in header]
    if missing:
        raise DataError(f"{path}: no column {', '.join(missing)} (header: {','.join(header)})")
    cols = {h: [] for h in header}
    for k, ln in enumerate(lines[1:], start=2):
        cells = ln.strip().split(",")
        if len(cells) != len(header):
            raise DataError(f"{path}: row {k} has {len(cells)} cells, the header {len(header)}")
        try:
            for h, c in zip(header, cells):
                cols[h].append(float(c))
        except ValueError:
            raise DataError(f"{path}: row {k} has a cell that is not a number")
    return cols


def read_csv_rows(path, what):
    """A plain CSV table (header line first) as a list of {column: text}."""
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        raise DataError(f"{path}: no such file ({what})")
    except OSError as e:
        raise DataError(f"{path}: {e.strerror}")


def _num(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_sweep_csv(path):
    """sweep.csv (shear_sweep.py) as a list of dicts, numbers as floats (nan where blank), 'run' text."""
    rows = read_csv_rows(path, "the sweep's table: run tools/shear_sweep.py first")
    need = ("friction", "sigma_kPa", "seed", "phi_peak_deg", "phi_residual_deg")
    if rows and any(c not in rows[0] for c in need):
        raise DataError(f"{path}: not a sweep table (needs columns {', '.join(need)})")
    out = []
    for r in rows:
        out.append({k: (v if k in ("run", "status") else _num(v)) for k, v in r.items()})
    return out


def read_envelopes_csv(path):
    """envelopes.csv (shear_sweep.py) as a list of dicts (numbers as floats, 'kind' text)."""
    rows = read_csv_rows(path, "the sweep's envelopes")
    return [{k: (v if k == "kind" else _num(v)) for k, v in r.items()} for r in rows]


def mean_sd(values):
    """(mean, sample SD, n) of the finite values; SD is nan for fewer than two."""
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    n = len(v)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(v) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1)) if n > 1 else float("nan")
    return m, sd, n


def case_stats(rows, key):
    """{(friction, sigma_kPa): (mean, SD, n)} of column `key` over the rows of each case (its seeds)."""
    groups = {}
    for r in rows:
        groups.setdefault((r["friction"], r["sigma_kPa"]), []).append(r.get(key, float("nan")))
    return {case: mean_sd(v) for case, v in sorted(groups.items())}


def run_label(results, run_dir):
    """'mu 0.68, 50 kPa' (+ ', seed k' for a run on a packing of its own), from the summary, else the
    folder's name."""
    mu, s = results.get("friction"), results.get("normal_stress_Pa")
    if not isinstance(mu, (int, float)) or not isinstance(s, (int, float)):
        return os.path.basename(os.path.normpath(run_dir))
    label = f"mu {mu:g}, {s / 1e3:g} kPa"
    base = os.path.basename(os.path.normpath(run_dir))
    if "_seed" in base:
        label += ", seed " + base.rsplit("_seed", 1)[1]
    return label


# ---- figures -------------------------------------------------------------------------------------

def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise DataError(f"this Python ({sys.executable}) has no matplotlib: use /usr/bin/python3")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _style(values):
    """A colour per distinct value (viridis, in order)."""
    plt = _pyplot()
    values = sorted(set(values))
    cmap = plt.get_cmap("viridis")
    n = max(len(values) - 1, 1)
    return {v: cmap(0.9 * i / n) for i, v in enumerate(values)}


LINESTYLES = ("-", "--", ":", "-.")


def _zero(v, eps=5e-3):
    """v, with a rounding-noise value printed as 0 rather than -0.00."""
    return 0.0 if abs(v) < eps else v


def plot_curves(run_dirs, png):
    """shear_curves.png: tau/sigma_n and the platen's rise against the travel, one line per run;
    colour by friction, line style by normal stress; the summary's peak marked."""
    plt = _pyplot()
    runs = []
    for d in run_dirs:
        doc, res = read_summary(d)
        runs.append((d, res, read_shear_csv(os.path.join(d, "shear.csv"))))
    if not runs:
        raise DataError("no run to draw")
    colours = _style([r[1].get("friction", 0.0) for r in runs])
    sigmas = sorted({r[1].get("normal_stress_Pa", 0.0) for r in runs})
    styles = {s: LINESTYLES[i % len(LINESTYLES)] for i, s in enumerate(sigmas)}
    runs.sort(key=lambda r: (r[1].get("friction", 0.0), r[1].get("normal_stress_Pa", 0.0), r[0]))
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 7.5),
                                   gridspec_kw={"height_ratios": [3, 2]})
    labels = [run_label(res, d) for d, res, _ in runs]
    repeated = len(set(labels)) < len(labels)  # the same case twice: tell the runs apart
    if repeated:
        cycle = plt.get_cmap("tab10")
    for k, (d, res, c) in enumerate(runs):
        col = colours[res.get("friction", 0.0)] if not repeated else cycle(k % 10)
        ls = styles[res.get("normal_stress_Pa", 0.0)]
        x = c["shear_displacement_mm"]
        lab = labels[k]
        if repeated:
            lab += f" ({os.path.join(os.path.basename(os.path.dirname(os.path.abspath(d))), os.path.basename(os.path.abspath(d)))})"
        ax1.plot(x, c["tau_over_sigma"], color=col, ls=ls, lw=1.3, label=lab)
        ax2.plot(x, c["platen_rise_mm"], color=col, ls=ls, lw=1.3)
        xp, rp = res.get("peak_shear_displacement_mm"), res.get("peak_tau_over_sigma")
        if isinstance(xp, (int, float)) and isinstance(rp, (int, float)):
            ax1.plot([xp], [rp], "o", color=col, ms=5, mec="k", mew=0.6)
    ax1.set_ylabel(r"$\tau / \sigma_n$ (upper half)")
    ax1.axhline(0, color="0.6", lw=0.6)
    ax1.grid(alpha=0.3)
    ax1.set_title("Direct shear: stress ratio and dilation (dot: the reported peak, smoothed)")
    ax2.set_xlabel("shear displacement (mm)")
    ax2.set_ylabel("platen rise (mm, dilation +)")
    ax2.axhline(0, color="0.6", lw=0.6)
    ax2.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0, 0.78, 1))
    if len(runs) <= 12 or repeated:
        handles, labels = ax1.get_legend_handles_labels()
    else:  # a key instead: colour is the friction, line style the normal stress
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], color=c, lw=2) for c in colours.values()]
        labels = [f"mu {m:g}" for m in colours]
        handles += [Line2D([], [], color="0.3", ls=styles[s]) for s in sigmas]
        labels += [f"{s / 1e3:g} kPa" for s in sigmas]
    fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.79, 0.97), fontsize=8, frameon=False)
    fig.savefig(png, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return png


def plot_peak_vs_friction(rows, png):
    """shear_peak_vs_friction.png: phi_peak (solid) and phi_residual (dashed) against mu, one colour
    per normal stress; error bars (1 SD over the packings) where a case has several."""
    plt = _pyplot()
    if not rows:
        raise DataError("the sweep has no finished run to draw")
    peak, resid = case_stats(rows, "phi_peak_deg"), case_stats(rows, "phi_residual_deg")
    sigmas = sorted({s for _, s in peak})
    colours = _style(sigmas)
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    mus = sorted({m for m, _ in peak})
    for s in sigmas:
        for stats, ls, mk, what in ((peak, "-", "o", "peak"), (resid, "--", "s", "residual")):
            pts = [(m, *stats[(m, s)]) for m in mus if (m, s) in stats and stats[(m, s)][2] > 0]
            if not pts:
                continue
            x = [p[0] for p in pts]
            y = [p[1] for p in pts]
            e = [p[2] if math.isfinite(p[2]) else 0.0 for p in pts]
            kw = dict(color=colours[s], ls=ls, marker=mk, ms=5, lw=1.4,
                      mfc=colours[s] if what == "peak" else "white",
                      label=fr"$\phi_{{{what}}}$, $\sigma$ = {s:g} kPa")
            if any(v > 0 for v in e):
                ax.errorbar(x, y, yerr=e, capsize=3, **kw)
            else:
                ax.plot(x, y, **kw)
    top = max(mus) if mus else 1.0
    xs = [top * i / 50 for i in range(51)]
    ax.plot(xs, [math.degrees(math.atan(v)) for v in xs], color="0.5", lw=0.8, ls=":",
            label=r"$\phi = \phi_\mu$ (grain contact)")
    ax.set_xlabel(r"grain friction $\mu = \tan\phi_\mu$")
    ax.set_ylabel("friction angle of the sample (deg)")
    n = max((st[2] for st in peak.values()), default=1)
    ax.set_title("Peak and residual friction angle" + (f" (mean $\\pm$ SD of {n} packings)" if n > 1 else ""))
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: (0 if "peak" in labels[i] else 1 if "residual" in labels[i] else 2))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return png


def plot_envelopes(rows, envelopes, png):
    """shear_envelopes.png: tau against sigma_n per friction with the fitted lines; the peak on the
    left, the residual on the right."""
    plt = _pyplot()
    if not rows:
        raise DataError("the sweep has no finished run to draw")
    mus = sorted({r["friction"] for r in rows})
    colours = _style(mus)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    smax = max(r["sigma_n_kPa"] for r in rows if math.isfinite(r.get("sigma_n_kPa", float("nan"))))
    xs = [0.0, 1.08 * smax]
    for ax, kind, col in zip(axes, ("peak", "residual"), ("tau_peak_kPa", "tau_residual_kPa")):
        for m in mus:
            pts = [(r["sigma_n_kPa"], r[col]) for r in rows if r["friction"] == m]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color=colours[m], ms=5,
                    mfc=colours[m] if kind == "peak" else "white")
            env = [e for e in envelopes if e.get("kind") == kind and e.get("friction") == m]
            if not env:
                continue
            e = env[0]
            lab = f"mu {m:g}"
            if math.isfinite(e.get("phi_deg", float("nan"))):
                ax.plot(xs, [e["c_kPa"] + x * math.tan(math.radians(e["phi_deg"])) for x in xs],
                        color=colours[m], lw=1.3,
                        label=f"{lab}: c {_zero(e['c_kPa']):.2f} kPa, $\\phi$ {e['phi_deg']:.1f}$^\\circ$")
                lab = None
            if math.isfinite(e.get("phi_origin_deg", float("nan"))):
                ax.plot(xs, [x * math.tan(math.radians(e["phi_origin_deg"])) for x in xs],
                        color=colours[m], lw=1.0, ls=":",
                        label=(f"{lab}, " if lab else "   ") + f"c = 0: $\\phi$ {e['phi_origin_deg']:.1f}$^\\circ$")
        ax.set_xlim(0, xs[1])
        ax.set_ylim(bottom=0)
        ax.set_xlabel(r"$\sigma_n$ (kPa)")
        ax.set_title(f"{kind}: " + r"$\tau = c + \sigma_n \tan\phi$ (solid), $c = 0$ (dotted)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_ylabel(r"$\tau$ (kPa)")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return png


def plot_band(run_dir, png):
    """The last snapshot's displacement (x) and rotation (about y) fields in a slice at mid-y."""
    import glob
    try:
        import h5py
    except ImportError as e:
        raise DataError(f"--band needs h5py (python3-h5py): {e}")
    plt = _pyplot()
    import numpy as np
    snaps = sorted(glob.glob(os.path.join(run_dir, "particles_*.h5")))
    if not snaps:
        raise DataError(f"{run_dir}: no particles_*.h5 snapshot")
    with h5py.File(snaps[-1], "r") as f:
        if "rotation" not in f:
            raise DataError(f"{snaps[-1]}: no rotation field (a snapshot of an older fedem)")
        x, r, u, rot = f["position"][:], f["radius"][:], f["displacement"][:], f["rotation"][:]
    d = 2 * float(np.mean(r))
    ymid = 0.5 * (x[:, 1].min() + x[:, 1].max())
    m = np.abs(x[:, 1] - ymid) < 2 * d
    travel = read_summary(run_dir)[1].get("shear_displacement_mm")
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for ax, val, label, cmap in ((axes[0], 1e3 * u[m, 0], "displacement along x (mm)", "viridis"),
                                 (axes[1], rot[m, 1], "rotation about y (rad)", "coolwarm")):
        lim = np.percentile(np.abs(val), 98)
        sc = ax.scatter(1e3 * x[m, 0], 1e3 * x[m, 2], s=(72.0 * 1e3 * r[m] / 3.0) ** 2 / 4, c=val, cmap=cmap,
                        vmin=-lim if cmap == "coolwarm" else None, vmax=lim, edgecolors="none")
        ax.set_aspect("equal")
        ax.set_ylabel("z (mm)")
        fig.colorbar(sc, ax=ax, label=label, shrink=0.9)
    axes[1].set_xlabel("x (mm)")
    axes[0].set_title(f"{os.path.basename(os.path.normpath(run_dir))}: the grains within {1e3 * 2 * d:.0f} mm of "
                      f"mid-y after {travel:.1f} mm of travel" if travel else os.path.basename(run_dir))
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def sweep_run_dirs(sweep_dir, rows):
    return [os.path.join(sweep_dir, r["run"]) for r in rows if r.get("run")]


def plot_sweep(sweep_dir, fig_dir=None, curves=True):
    """The figures of a sweep folder (its sweep.csv and envelopes.csv); returns the PNG paths."""
    fig_dir = fig_dir or sweep_dir
    os.makedirs(fig_dir, exist_ok=True)
    rows = read_sweep_csv(os.path.join(sweep_dir, "sweep.csv"))
    rows = [r for r in rows if math.isfinite(r["phi_peak_deg"])]
    env_path = os.path.join(sweep_dir, "envelopes.csv")
    envelopes = read_envelopes_csv(env_path) if os.path.exists(env_path) else []
    out = []
    if curves:
        out.append(plot_curves(sweep_run_dirs(sweep_dir, rows), os.path.join(fig_dir, "shear_curves.png")))
    out.append(plot_peak_vs_friction(rows, os.path.join(fig_dir, "shear_peak_vs_friction.png")))
    out.append(plot_envelopes(rows, envelopes, os.path.join(fig_dir, "shear_envelopes.png")))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="plot_shear.py", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="*", metavar="RUN_DIR", help="run folders (shear.csv, summary.json)")
    p.add_argument("--sweep", metavar="OUT", help="a shear_sweep.py folder: its sweep.csv, envelopes.csv")
    p.add_argument("--band", metavar="RUN_DIR", help="the shear band of one run (shear_band.png)")
    p.add_argument("--out", metavar="FIG_DIR", help="where the PNG files go")
    a = p.parse_args(argv)
    if not a.runs and not a.sweep and not a.band:
        p.error("give RUN_DIR(s), --sweep OUT or --band RUN_DIR")
    try:
        fig_dir = a.out or a.sweep or (a.runs[0] if a.runs else a.band)
        os.makedirs(fig_dir, exist_ok=True)
        written = []
        if a.band:
            if not os.path.isdir(a.band):
                raise DataError(f"{a.band}: no such folder")
            written.append(plot_band(a.band, os.path.join(fig_dir, "shear_band.png")))
        if a.sweep:
            written += plot_sweep(a.sweep, fig_dir, curves=not a.runs)
        if a.runs:
            for d in a.runs:
                if not os.path.isdir(d):
                    raise DataError(f"{d}: no such folder")
            written.insert(0, plot_curves(a.runs, os.path.join(fig_dir, "shear_curves.png")))
    except DataError as e:
        print(f"plot_shear.py: error: {e}", file=sys.stderr)
        return 1
    for w in written:
        print(f"wrote {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

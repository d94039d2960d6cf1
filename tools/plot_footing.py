#!/usr/bin/env python3
"""The strip footing study's curves (fedem -study footing) from one or more run
directories (typically the N = 0, 1 and 2 runs), as PNG files:
  footing_load_settlement.png   pressure against settlement (or s/B with --s-over-b), one curve per
                                run; an increment that did not reach equilibrium (the failure) is
                                drawn as a cross at the end of its curve; the bearing capacity of
                                summary.json, if there, is in the legend;
  footing_geogrid.png           from geogrid_profiles.csv: the largest downward displacement and
                                the largest Sxx of each sheet against the pressure (runs without a
                                geogrid have no such file and are left out).
Each run is labelled by its number of sheets N (summary.json's geogrid_sheets, else the number of
sheets in geogrid_profiles.csv, else the directory's name).

Usage: tools/plot_footing.py OUT_DIR [OUT_DIR ...] [-o DIR] [--s-over-b]   (default DIR: the first OUT_DIR)
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import measure_csv  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_run(out_dir):
    """The run's curve, its geogrid maxima (None without a geogrid) and its summary ({} if none)."""
    curve_path = os.path.join(out_dir, "load_settlement.csv")
    if not os.path.exists(curve_path):
        raise SystemExit(f"{out_dir}: no load_settlement.csv (is it a footing study's -out_dir?)")
    curve, _ = measure_csv.read(curve_path)
    profiles_path = os.path.join(out_dir, "geogrid_profiles.csv")
    profiles = measure_csv.read(profiles_path)[0] if os.path.exists(profiles_path) else None
    summary = {}
    summary_path = os.path.join(out_dir, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    return curve, profiles, summary


def run_label(out_dir, profiles, summary):
    results = summary.get("results", summary)
    if "geogrid_sheets" in results:
        return f"N = {results['geogrid_sheets']}"
    if profiles is not None and profiles["sheet"].size:
        return f"N = {int(profiles['sheet'].max()) + 1}"
    return os.path.basename(os.path.normpath(out_dir))


def sheet_name(sheet, sheets):
    """Sheet 0 is the lowest; with two sheets the paper speaks of the upper and the lower layer."""
    if sheets == 1:
        return ""
    if sheets == 2:
        return ", upper" if sheet == 1 else ", lower"
    return f", sheet {sheet}"


def labels_of(runs):
    """One label per run; runs with the same N are told apart by their directory's name."""
    labels = [run_label(d, r[1], r[2]) for d, r in runs]
    return [f"{lab} ({os.path.basename(os.path.normpath(d))})" if labels.count(lab) > 1 else lab
            for lab, (d, _) in zip(labels, runs)]


def plot_curves(runs, s_over_b, path):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for label, (out_dir, (curve, profiles, summary)) in zip(labels_of(runs), runs):
        results = summary.get("results", summary)
        if "bearing_capacity_kPa" in results:
            bound = " =" if results.get("failure_reached", True) else " >="
            label += f" (q_u{bound} {results['bearing_capacity_kPa']:.4g} kPa)"
        s = curve["s_over_B"] if s_over_b else curve["settlement_mm"]
        q = curve["pressure_kPa"]
        held = curve["converged"] == 1
        # The curve starts at the seated footing (q = 0 on this axis, s = 0 by definition).
        (line,) = ax.plot(np.r_[0.0, q[held]], np.r_[0.0, s[held]], marker="o", ms=3, label=label)
        if (~held).any():
            ax.plot(q[~held], s[~held], "x", ms=8, color=line.get_color())
    ax.set_xlabel("footing pressure q (kPa)")
    ax.set_ylabel("settlement s / B (-)" if s_over_b else "settlement s (mm)")
    ax.invert_yaxis()
    ax.grid(True, alpha=0.3)
    ax.legend(title="x: increment without equilibrium", fontsize=8, title_fontsize=8)
    ax.set_title("Load-settlement curves")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_geogrid(runs, path):
    with_grid = [(lab, r) for lab, (d, r) in zip(labels_of(runs), runs) if r[1] is not None and r[1]["sheet"].size]
    if not with_grid:
        return False
    fig, (ax_w, ax_s) = plt.subplots(1, 2, figsize=(11, 4.5))
    for label, (_, profiles, _) in with_grid:
        sheets = int(profiles["sheet"].max()) + 1
        for sheet in range(sheets):
            rows = profiles["sheet"] == sheet
            q = profiles["pressure_kPa"][rows]
            name = label + sheet_name(sheet, sheets)
            ax_w.plot(q, profiles["max_downward_displacement_mm"][rows], marker="o", ms=3, label=name)
            ax_s.plot(q, profiles["max_sxx_MPa"][rows], marker="o", ms=3, label=name)
    ax_w.set_ylabel("largest downward displacement of the sheet (mm)")
    ax_s.set_ylabel("largest Sxx of the sheet (MPa)")
    for ax in (ax_w, ax_s):
        ax.set_xlabel("footing pressure q (kPa)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Geogrid maxima at each increment held in equilibrium")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dirs", nargs="+")
    ap.add_argument("-o", "--output-dir", help="where the PNG files go (default: the first OUT_DIR)")
    ap.add_argument("--s-over-b", action="store_true", help="settlement as s/B instead of mm")
    a = ap.parse_args()
    runs = [(d, read_run(d)) for d in a.out_dirs]
    out = a.output_dir or a.out_dirs[0]
    os.makedirs(out, exist_ok=True)
    curves = os.path.join(out, "footing_load_settlement.png")
    plot_curves(runs, a.s_over_b, curves)
    print(f"wrote {curves}")
    grid = os.path.join(out, "footing_geogrid.png")
    if plot_geogrid(runs, grid):
        print(f"wrote {grid}")
    else:
        print("no geogrid_profiles.csv with rows: no geogrid plot")


if __name__ == "__main__":
    main()

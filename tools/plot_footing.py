#!/usr/bin/env python3
"""The strip footing study's curves (fedem -study footing) from one or more run
directories (typically the N = 0, 1 and 2 runs), as PNG files:
  footing_load_settlement.png   pressure against settlement (or s/B with --s-over-b), one curve per
                                run; an increment that did not reach equilibrium (the failure) is
                                drawn as a cross at the end of its curve; the bearing capacity of
                                summary.json, if there, is in the legend;
  footing_geogrid.png           from geogrid_profiles.csv: the largest downward displacement and
                                the largest Sxx of each sheet against the pressure (runs without a
                                geogrid have no such file and are left out);
  footing_geogrid_along_x.png   from the geogrid field file of the increment held at
                                --field-pressure (default 125 kPa): each sheet's downward
                                displacement, averaged across the width (y), and the mean Sxx of its
                                longitudinal ribs, against the distance from the footing's centre
                                line in B. A table of each sheet's largest displacement, the
                                half-width within which its mean sag exceeds a tenth of its peak,
                                and its largest rib Sxx is printed. Needs h5py.
Each run is labelled by its number of sheets N (summary.json's geogrid_sheets, else the number of
sheets in geogrid_profiles.csv, else the directory's name).

Usage: tools/plot_footing.py OUT_DIR [OUT_DIR ...] [-o DIR] [--s-over-b] [--field-pressure KPA]
       (default DIR: the first OUT_DIR)
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib), and for the fields along x
h5py (python3-h5py).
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


def field_file(out_dir, curve, summary, pressure_kpa):
    """The geogrid field file of the increment held at pressure_kpa, or None: named by the curve's
    step column. A curve without one (an older fedem) gives the file of the row's rank in step
    order when the run wrote exactly one geogrid file per row (no other snapshots), else only the
    -footing_field_pressure file that summary.json names."""
    held = (curve["converged"] == 1) & (np.abs(curve["pressure_kPa"] - pressure_kpa) < 1e-6 * pressure_kpa)
    if not held.any():
        return None
    if "step" in curve:
        name = f"geogrid_{int(curve['step'][held][0]):09d}.h5"
    else:
        files = sorted(f for f in os.listdir(out_dir) if f.startswith("geogrid_") and f.endswith(".h5"))
        field_kpa = 125.0  # -footing_field_pressure, from the run's options when given
        words = summary.get("options", "").split()
        if "-footing_field_pressure" in words[:-1]:
            field_kpa = 1e-3 * float(words[words.index("-footing_field_pressure") + 1])
        name = None
        if len(files) == len(curve["pressure_kPa"]):
            name = files[int(np.flatnonzero(held)[0])]
        elif abs(pressure_kpa - field_kpa) < 1e-6 * field_kpa:
            name = summary.get("results", summary).get("geogrid_fields_at_field_pressure")
    path = os.path.join(out_dir, name) if name else None
    return path if path and os.path.exists(path) else None


def sheet_profiles(path, center_x, width):
    """Per sheet (0 the lowest): bin centres in B from the centre line, the mean downward
    displacement (m) per bin, the mean Sxx (Pa) of the longitudinal-rib bricks per bin, the largest
    downward displacement and the largest rib Sxx."""
    import h5py

    with h5py.File(path, "r") as f:
        pos, disp = f["node_position"][:], f["displacement"][:]
        conn, group, sxx = f["connectivity"][:], f["group"][:], f["sxx"][:]
        active = f["active"][:] != 0 if "active" in f else np.ones(len(group), bool)
    ref = pos  # node_position is the reference position; displacement is from it
    if center_x is None:  # the sheets are centred under the footing in fedem's decks
        center_x = 0.5 * (ref[:, 0].min() + ref[:, 0].max())
    groups = sorted(set(group[active]), key=lambda g: ref[conn[(group == g) & active]].reshape(-1, 3)[:, 2].mean())
    out = []
    for g in groups:
        cells = conn[(group == g) & active]
        nodes = np.unique(cells)
        xi = (ref[nodes, 0] - center_x) / width
        sag = -disp[nodes, 2]
        edges = np.linspace(xi.min(), xi.max(), 41)
        k = np.clip(np.digitize(xi, edges) - 1, 0, len(edges) - 2)
        count = np.bincount(k, minlength=len(edges) - 1)
        mean_sag = np.bincount(k, sag, len(edges) - 1) / np.maximum(count, 1)
        # Longitudinal ribs: bricks longer along x than across.
        ext = ref[cells].max(axis=1) - ref[cells].min(axis=1)
        rib = ext[:, 0] > 1.5 * ext[:, 1]
        cx = (ref[cells[rib]].mean(axis=1)[:, 0] - center_x) / width
        kc = np.clip(np.digitize(cx, edges) - 1, 0, len(edges) - 2)
        cc = np.bincount(kc, minlength=len(edges) - 1)
        mean_sxx = np.bincount(kc, sxx[(group == g) & active][rib], len(edges) - 1) / np.maximum(cc, 1)
        mean_sxx[cc == 0] = np.nan
        mid = 0.5 * (edges[1:] + edges[:-1])
        out.append((mid[count > 0], mean_sag[count > 0], mid, mean_sxx, sag.max(),
                    sxx[(group == g) & active][rib].max() if rib.any() else np.nan))
    return out


def half_width(mid, mean_sag, fraction=0.1):
    """The largest |distance| (in B) of a bin whose mean sag exceeds fraction x the peak."""
    above = mean_sag > fraction * mean_sag.max()
    return float(np.abs(mid[above]).max()) if above.any() else 0.0


def plot_along_x(runs, pressure_kpa, path):
    rows = []
    fig, (ax_w, ax_s) = plt.subplots(1, 2, figsize=(11, 4.5))
    for label, (out_dir, (curve, profiles, summary)) in zip(labels_of(runs), runs):
        if profiles is None or not profiles["sheet"].size:
            continue
        f = field_file(out_dir, curve, summary, pressure_kpa)
        if f is None:
            print(f"{out_dir}: no geogrid field of an increment held at {pressure_kpa:g} kPa: left out")
            continue
        results = summary.get("results", summary)
        width = results.get("footing_width_m", 0.076)
        sheets = sheet_profiles(f, results.get("footing_center_x_m"), width)
        for k, (mid, sag, mids, sxx, sag_max, sxx_max) in enumerate(sheets):
            name = label + sheet_name(k, len(sheets))
            ax_w.plot(mid, 1e3 * sag, marker="o", ms=2, label=name)
            ax_s.plot(mids, 1e-6 * sxx, marker="o", ms=2, label=name)
            rows.append((name, os.path.basename(f), 1e3 * sag_max, half_width(mid, sag), 1e-6 * sxx_max))
    if not rows:
        plt.close(fig)
        return False
    ax_w.set_ylabel("downward displacement, mean across the width (mm)")
    ax_w.invert_yaxis()
    ax_s.set_ylabel("Sxx of the longitudinal ribs, mean (MPa)")
    for ax in (ax_w, ax_s):
        ax.set_xlabel("distance from the footing's centre line, x / B")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Geogrid sheets at q = {pressure_kpa:g} kPa")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"q = {pressure_kpa:g} kPa: sheet, field file, largest downward displacement (mm), half-width of "
          "the mean sag above a tenth of its peak (B), largest rib Sxx (MPa)")
    for r in rows:
        print(f"  {r[0]:<22} {r[1]:<22} {r[2]:9.6g} {r[3]:6.2f} {r[4]:9.4f}")
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dirs", nargs="+")
    ap.add_argument("-o", "--output-dir", help="where the PNG files go (default: the first OUT_DIR)")
    ap.add_argument("--s-over-b", action="store_true", help="settlement as s/B instead of mm")
    ap.add_argument("--field-pressure", type=float, default=125.0,
                    help="the increment (kPa) whose geogrid fields are drawn along x (default 125)")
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
        return
    along = os.path.join(out, "footing_geogrid_along_x.png")
    if plot_along_x(runs, a.field_pressure, along):
        print(f"wrote {along}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Maps of fedem's box measurements (docs/model.md section 4) at the end of a stage, as PNG files in
OUT_DIR, from whichever of these the run wrote:
  stress_<STAGE>.csv          -> stress_<STAGE>.png: vertical (s_zz) and horizontal (s_xx)
                                 Love-Weber stress in the xz plane, kPa, compression positive
  stress_profile_<STAGE>.csv  -> stress_profile_<STAGE>.png: s_zz and s_xx down the column
  porosity_<STAGE>.csv        -> porosity_<STAGE>.png: porosity in the xz plane
  porosity_change_<A>_to_<STAGE>.csv (with --change-from A) -> porosity_change_<A>_to_<STAGE>.png
A grid with several boxes along y is shown as the mean over them.

Usage: tools/plot_fields.py OUT_DIR STAGE [--change-from A]
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import measure_csv  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def grid_of(comments):
    """(n, size, lo) of the box grid from the "# N x N x N boxes of a x b x c m from (x, y, z) m" line."""
    num = r"([-+0-9.eE]+)"
    pat = rf"(\d+) x (\d+) x (\d+) boxes of {num} x {num} x {num} m from \({num}, {num}, {num}\) m"
    for c in comments:
        m = re.search(pat, c)
        if m:
            g = [float(v) for v in m.groups()]
            return [int(v) for v in g[:3]], g[3:6], g[6:9]
    raise SystemExit("no box grid description in the file's comments")


def xz_map(cols, comments, value):
    """The value of each (i, k) box, averaged over j: array [k, i], and the x and z box edges."""
    (nx, ny, nz), size, lo = grid_of(comments)
    m = np.zeros((nz, nx))
    i, k = cols["i"].astype(int), cols["k"].astype(int)
    np.add.at(m, (k, i), value)
    m /= ny
    return m, lo[0] + size[0] * np.arange(nx + 1), lo[2] + size[2] * np.arange(nz + 1)


def map_figure(panels, title, out):
    xe, ze = panels[0][1], panels[0][2]
    aspect = (xe[-1] - xe[0]) / (ze[-1] - ze[0])  # panels as wide as the region is
    width = min(max(4.0 * aspect + 1.8, 3.5), 10.0)
    fig, axes = plt.subplots(1, len(panels), figsize=(width * len(panels), 4.6), squeeze=False)
    for ax, (m, xe, ze, label, cmap, centred) in zip(axes[0], panels):
        vmax = np.nanmax(np.abs(m)) if centred else None
        mesh = ax.pcolormesh(xe, ze, m, cmap=cmap, shading="flat",
                             vmin=-vmax if centred else None, vmax=vmax)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        fig.colorbar(mesh, ax=ax, label=label, shrink=0.85)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("stage")
    ap.add_argument("--change-from", help="the first stage of a -measure_porosity_change pair")
    a = ap.parse_args()
    st = measure_csv.stage_file(a.stage)
    path = lambda name: os.path.join(a.out_dir, name)  # noqa: E731
    made = 0
    if os.path.exists(path(f"stress_{st}.csv")):
        cols, com = measure_csv.read(path(f"stress_{st}.csv"))
        szz, xe, ze = xz_map(cols, com, cols["s_zz"] / 1e3)
        sxx, _, _ = xz_map(cols, com, cols["s_xx"] / 1e3)
        map_figure([(szz, xe, ze, "s_zz (kPa)", "viridis", False), (sxx, xe, ze, "s_xx (kPa)", "viridis", False)],
                   f"Love-Weber stress at the end of '{a.stage}' (compression positive)", path(f"stress_{st}.png"))
        made += 1
    if os.path.exists(path(f"stress_profile_{st}.csv")):
        cols, com = measure_csv.read(path(f"stress_profile_{st}.csv"))
        fig, ax = plt.subplots(figsize=(5, 6))
        ax.plot(cols["s_zz"] / 1e3, cols["z"], "o-", label="s_zz (vertical)")
        ax.plot(cols["s_xx"] / 1e3, cols["z"], "s--", label="s_xx (horizontal)")
        ax.set_xlabel("stress (kPa), compression positive")
        ax.set_ylabel("z (m)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        line = next((c for c in com if "under the line" in c), "")
        m = re.search(r"x = ([-+0-9.eE]+) m, y = ([-+0-9.eE]+) m", line)
        where = f" under x = {float(m.group(1)):.4g} m" if m else ""
        ax.set_title(f"vertical stress profile{where}\nend of '{a.stage}'", fontsize=10)
        fig.tight_layout()
        fig.savefig(path(f"stress_profile_{st}.png"), dpi=120)
        plt.close(fig)
        print(path(f"stress_profile_{st}.png"))
        made += 1
    if os.path.exists(path(f"porosity_{st}.csv")):
        cols, com = measure_csv.read(path(f"porosity_{st}.csv"))
        n, xe, ze = xz_map(cols, com, cols["porosity"])
        map_figure([(n, xe, ze, "porosity (-)", "cividis", False)],
                   f"porosity at the end of '{a.stage}' (exact sphere-box volumes)", path(f"porosity_{st}.png"))
        made += 1
    if a.change_from:
        name = f"porosity_change_{measure_csv.stage_file(a.change_from)}_to_{st}"
        cols, com = measure_csv.read(path(name + ".csv"))
        d, xe, ze = xz_map(cols, com, cols["change"] * 100)
        map_figure([(d, xe, ze, "porosity change (percentage points)", "RdBu_r", True)],
                   f"porosity change from '{a.change_from}' to '{a.stage}'", path(name + ".png"))
        made += 1
    if made == 0:
        raise SystemExit(f"plot_fields.py: no stress, profile or porosity file of stage '{a.stage}' in {a.out_dir}")


if __name__ == "__main__":
    main()

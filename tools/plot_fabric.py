#!/usr/bin/env python3
"""Rose diagrams of the contact orientations (docs/model.md section 4) from a fedem run's
rose_<stage>.csv and fabric_<stage>.csv (-measure_fabric_at STAGE): one polar histogram per plane
(xz, yz, xy), each bin drawn twice (theta and theta + 180 deg: a contact has no sign), radius the
fraction of that plane's contacts, with the fabric tensor and its principal values in the titles.

Usage: tools/plot_fabric.py OUT_DIR STAGE [-o PNG]     (default PNG: OUT_DIR/rose_<STAGE>.png)
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import measure_csv  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("stage")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    stage = measure_csv.stage_file(a.stage)
    rose, _ = measure_csv.read(os.path.join(a.out_dir, f"rose_{stage}.csv"))
    fab, comments = measure_csv.read(os.path.join(a.out_dir, f"fabric_{stage}.csv"))
    lo, hi = np.radians(rose["angle_lo"]), np.radians(rose["angle_hi"])
    width = hi - lo
    fig, axes = plt.subplots(1, 3, subplot_kw={"projection": "polar"}, figsize=(13, 4.8))
    planes = [("xz", "x", "z"), ("yz", "y", "z"), ("xy", "x", "y")]
    for ax, (plane, u, v) in zip(axes, planes):
        counts = rose[plane]
        frac = counts / max(counts.sum(), 1)
        for shift in (0.0, np.pi):
            ax.bar(lo + shift, frac, width=width, align="edge", color="tab:blue", edgecolor="k", linewidth=0.4)
        ax.set_title(f"{plane} plane ({int(counts.sum())} contacts)\nangle from +{u} towards +{v}", fontsize=10)
        ax.set_yticklabels([])
    p = {k: fab[k][0] for k in fab}
    fig.suptitle(
        f"contact orientations at the end of '{a.stage}': {int(p['contacts'])} contacts; "
        f"Phi_xx = {p['phi_xx']:.3f}, Phi_yy = {p['phi_yy']:.3f}, Phi_zz = {p['phi_zz']:.3f}; "
        f"principal {p['eig_1']:.3f}, {p['eig_2']:.3f}, {p['eig_3']:.3f}",
        fontsize=10,
    )
    fig.tight_layout()
    out = a.output or os.path.join(a.out_dir, f"rose_{stage}.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()

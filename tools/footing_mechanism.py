#!/usr/bin/env python3
"""The failure mechanism of a strip footing run (fedem -study footing): how the grains moved during
one load increment, from the particle snapshots of that increment and of the state it started from
(the increment held before it).

For the increment (default: the run's last row, the failing one when the run failed) it prints
  - ds, the footing's settlement during the increment, and how far the grains touching its base
    moved down, in ds (about 1: they follow the rough base);
  - the depth of the moving zone: below the footing (|x - x_c| < B/2), the depth under the base
    down to which the grains' mean downward displacement exceeds a tenth of ds, in B;
  - the heave beside the footing: the largest mean upward displacement of the surface grains
    (those within one mean diameter of the local surface) in bins of B/4 between B/2 and 3B from
    the centre line, as a fraction of ds, and where it is;
and draws footing_mechanism.png: the grains' displacement during the increment on an x-z grid of
cells B/4 wide (averaged across the width, y), its size over ds in colour, arrows for its direction.
General shear shows as a deep wedge under the footing with the surface heaving beside it; punching
as a column pushed down under the footing with little heave.

Rows are matched to snapshots by the curve's step column (particles_<step>.h5).

Usage: tools/footing_mechanism.py OUT_DIR [--pressure KPA] [-o PNG]
  --pressure: the increment ending at this target pressure (default: the last row)
Needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import measure_csv  # noqa: E402

import numpy as np  # noqa: E402


def read_particles(path):
    import h5py

    with h5py.File(path, "r") as f:
        ids, x, r, u = f["id"][:], f["position"][:], f["radius"][:], f["displacement"][:]
    order = np.argsort(ids)
    return ids[order], x[order], r[order], u[order]


def snapshot_pair(out_dir, curve, pressure):
    """The row index k of the increment, the snapshot files at its end and at the start of the
    increment, and the row it started from: the row held before it (the start_step column names
    it; without it, the row before), or for the first increment the seated footing (None, None:
    the displacement since placement is then the increment's)."""
    if "step" not in curve:
        raise SystemExit(f"{out_dir}/load_settlement.csv has no step column (a run of an older fedem): "
                         "the increments' snapshots cannot be told apart")
    q = curve["pressure_kPa"]
    if pressure is None:
        k = len(q) - 1
    else:
        hit = np.flatnonzero(np.abs(q - pressure) < 1e-6 * max(pressure, 1.0))
        if not hit.size:
            raise SystemExit(f"{out_dir}: no increment at {pressure:g} kPa (rows: {', '.join(f'{v:g}' for v in q)})")
        k = int(hit[0])
    names = [os.path.join(out_dir, f"particles_{int(s):09d}.h5") for s in curve["step"]]
    if "start_step" in curve:  # a failed increment's successor starts from the held state again
        before = np.flatnonzero(curve["step"] == curve["start_step"][k])
        j = int(before[0]) if before.size else None
    else:
        j = k - 1 if k > 0 else None
    for n in [names[k]] + ([names[j]] if j is not None else []):
        if not os.path.exists(n):
            raise SystemExit(f"{n} is missing: the increment's snapshot is needed")
    return k, names[k], names[j] if j is not None else None, j


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--pressure", type=float, help="the increment ending at this target (kPa); default: the last")
    ap.add_argument("-o", "--output", help="the PNG (default OUT_DIR/footing_mechanism.png)")
    a = ap.parse_args()
    curve, _ = measure_csv.read(os.path.join(a.out_dir, "load_settlement.csv"))
    with open(os.path.join(a.out_dir, "summary.json")) as f:
        results = json.load(f)["results"]
    B, xc = results["footing_width_m"], results["footing_center_x_m"]
    k, end, start, j = snapshot_pair(a.out_dir, curve, a.pressure)
    ids, x, r, u1 = read_particles(end)
    if start is not None:
        ids0, _, _, u0 = read_particles(start)
        if not np.array_equal(ids, ids0):
            raise SystemExit(f"{start} and {end} hold different particles")
        du = u1 - u0
        ds = 1e-3 * (curve["settlement_mm"][k] - curve["settlement_mm"][j])
    else:
        du, ds = u1, 1e-3 * curve["settlement_mm"][k]
    if ds <= 0:
        raise SystemExit(f"the footing did not settle during the {curve['pressure_kPa'][k]:g} kPa increment")
    d_mean = 2 * r.mean()
    xi = (x[:, 0] - xc) / B
    under = np.abs(xi) < 0.5
    base = (x[under, 2] + r[under]).max()  # the footing's base rests on the highest grains under it
    depth = (base - x[:, 2]) / B

    # The moving zone under the footing: mean downward displacement per B/4 of depth.
    edges = np.arange(0.0, depth[under].max() + 0.25, 0.25)
    kb = np.clip(np.digitize(depth[under], edges) - 1, 0, len(edges) - 2)
    n = np.bincount(kb, minlength=len(edges) - 1)
    down = np.bincount(kb, -du[under, 2], len(edges) - 1) / np.maximum(n, 1)
    # The band from the base down to the first bin below a tenth of ds.
    still = np.flatnonzero((down <= 0.1 * ds) | (n == 0))
    zone = edges[still[0]] if still.size else edges[-1]

    # The heave beside it: surface grains (within a mean diameter of the highest grain of their
    # x bin) between B/2 and 3B from the centre line.
    xe = np.arange(-3.0, 3.0 + 1e-9, 0.25)
    kx = np.digitize(xi, xe) - 1
    heave, where = -np.inf, 0.0
    for j in range(len(xe) - 1):
        mid = 0.5 * (xe[j] + xe[j + 1])
        if abs(mid) < 0.5:
            continue
        sel = kx == j
        if not sel.any():
            continue
        top = (x[sel, 2] + r[sel]).max()
        surf = sel & (x[:, 2] + r > top - d_mean)
        h = du[surf, 2].mean()
        if h > heave:
            heave, where = h, mid
    q = curve["pressure_kPa"][k]
    held = "held" if curve["converged"][k] == 1 else "not held (the failure)"
    print(f"{a.out_dir}: the {q:g} kPa increment, {held}: ds = {1e3 * ds:.4g} mm")
    if start is None:
        print("  (the first increment: the grains' displacements count from the footing's placement, so they "
              "include its seating, which ds does not)")
    # The grains touching the base (their tops within a tenth of a mean diameter of it).
    touch = under & (x[:, 2] + r > base - 0.1 * d_mean)
    follow = -du[touch, 2].mean() / ds
    print(f"  the {int(touch.sum())} grains touching the base: mean downward displacement {follow:.3f} ds")
    print(f"  moving zone under the footing (mean downward displacement > 0.1 ds): {zone:.2f} B deep")
    print(f"  largest heave beside the footing: {heave / ds:.3f} ds at x - x_c = {where:+.3f} B")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    zmax = min(depth.max(), 3.0)
    ze = np.arange(-0.5, zmax + 1e-9, 0.25)
    xe2 = np.arange(np.floor(xi.min() * 4) / 4, xi.max() + 0.25, 0.25)
    ix = np.clip(np.digitize(xi, xe2) - 1, 0, len(xe2) - 2)
    iz = np.digitize(depth, ze) - 1
    ok = (iz >= 0) & (iz < len(ze) - 1)
    shape = (len(ze) - 1, len(xe2) - 1)
    flat = iz[ok] * shape[1] + ix[ok]
    cnt = np.bincount(flat, minlength=shape[0] * shape[1]).reshape(shape)
    mx = np.bincount(flat, du[ok, 0], shape[0] * shape[1]).reshape(shape) / np.maximum(cnt, 1)
    mz = np.bincount(flat, du[ok, 2], shape[0] * shape[1]).reshape(shape) / np.maximum(cnt, 1)
    mag = np.hypot(mx, mz) / ds
    mag[cnt == 0] = np.nan
    fig, ax = plt.subplots(figsize=(10, 4.2))
    pc = ax.pcolormesh(xe2, ze, mag, cmap="viridis", vmin=0, vmax=1, shading="flat")
    xm, zm = 0.5 * (xe2[1:] + xe2[:-1]), 0.5 * (ze[1:] + ze[:-1])
    X, Z = np.meshgrid(xm, zm)
    show = cnt > 0
    # Arrows in screen directions (quiver's default): up on the page is up in the sample.
    ax.quiver(X[show], Z[show], mx[show] / ds, mz[show] / ds, color="w", scale=12, width=0.002)
    ax.plot([-0.5, 0.5], [0, 0], "r-", lw=4, label="footing")
    ax.set_ylim(ze[-1], ze[0])
    ax.set_aspect("equal")
    ax.set_xlabel("x / B from the centre line")
    ax.set_ylabel("depth below the footing base / B")
    ax.set_title(f"Grain displacement during the {q:g} kPa increment, {held}, over the footing's "
                 f"{1e3 * ds:.3g} mm", fontsize=9)
    fig.colorbar(pc, ax=ax, label="|displacement| / ds (mean of a cell)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    out = a.output or os.path.join(a.out_dir, "footing_mechanism.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

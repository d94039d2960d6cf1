#!/usr/bin/env python3
"""Porosity profile of a saved packing (-pack_file) in thin horizontal slices.

    tools/porosity_profile.py PACKING.h5 [--slice 0.01] [--x-interior X0,X1] [--y-interior Y0,Y1]
                              [--csv FILE] [--against OTHER.h5] [--at Z ...]

Each slice [z, z + slice] is the interior of the box in x and y (by default one largest diameter
away from each side wall: the wall effect), from the sample's base to its top. The solid in a slice is
exact: a sphere wholly inside the interior in x and y adds the difference of two spherical caps
(V(t) = pi t^2 (3 r - t) / 3 for the part of height t below a plane), one that crosses its sides
the exact sphere-box volume (the closed form of src/dem/sphere_box_volume.hpp). The geogrid's ribs are not solid here: the
porosity is that of the sand alone (an SS-0 sheet of 3 x 1.3 mm ribs at a 34 mm pitch fills about
2 % of a 10 mm slice).

Slices that contain a sheet level (pack/sheet_levels) are marked '<- sheet'. With --against the
profile of a second packing (say the unreinforced one) is printed beside it, with the difference,
slice by slice. --at Z prints, for each Z, the porosity of the slice that holds it (used by the
tests: "z=...,n=...,ref=...,diff=..." lines). --csv writes the table.

Needs numpy and h5py (Debian: python3-numpy python3-h5py).
"""
import argparse
import sys

import numpy as np


def read_packing(path):
    import h5py

    with h5py.File(path, "r") as f:
        x, r = f["dem/x"][:], f["dem/radius"][:]
        pack = f["pack"]
        base, top = float(pack.attrs["base_z"]), float(pack.attrs["top_z"])
        levels = pack["sheet_levels"][:] if "sheet_levels" in pack else np.zeros(0)
        options = bytes(f["options"][:]).decode(errors="replace") if "options" in f else ""
    box, rib = None, 1.3e-3  # -fe_grid_rib_thickness's default
    words = options.split()
    for k, w in enumerate(words[:-1]):
        if w == "-dem_box":
            box = [float(v) for v in words[k + 1].split(",")]
        elif w == "-fe_grid_rib_thickness":
            rib = float(words[k + 1])
    if box is None or len(box) != 6:
        raise SystemExit(f"{path}: no -dem_box in its options: give --x-interior and --y-interior")
    return {"x": x, "r": r, "base": base, "top": top, "levels": np.asarray(levels, float), "box": box,
            "rib_thickness": rib}


def cap_below(r, t):
    """Volume of the part of a sphere of radius r below a plane at height t above its bottom."""
    t = np.clip(t, 0.0, 2.0 * r)
    return np.pi * t * t * (3.0 * r - t) / 3.0


# The exact volume of a sphere inside an axis-aligned box (the closed form of
# src/dem/sphere_box_volume.hpp, vectorised): used for the spheres that cross the interior's
# sides, so that a slice holds exactly the solid inside it.
def _cubic(z):
    return z - z ** 3 / 3.0


def _t_integral(a, z):
    a, z = np.broadcast_arrays(np.asarray(a, float), np.asarray(z, float))
    out = np.zeros(a.shape)
    h = np.sqrt(np.clip(1.0 - a * a, 0.0, None))
    pos = (a > 0) & (z > 0)
    full = pos & (h <= 0)
    out[full] = 0.25 * np.pi * _cubic(z[full])

    def u(a, h, z):
        q = np.sqrt(np.clip((h - z) * (h + z), 0.0, None))
        return (a * z * q / 3.0 + a * (h * h / 6.0 + 1.0 / 3.0) * np.arctan2(z, q)
                + 0.5 * _cubic(z) * np.arctan2(a, q) - np.arctan2(a * z, q) / 3.0)

    part = pos & (h > 0)
    lo = part & (z <= h)
    out[lo] = u(a[lo], h[lo], z[lo])
    hi = part & (z > h)
    out[hi] = u(a[hi], h[hi], h[hi]) + 0.25 * np.pi * (_cubic(z[hi]) - _cubic(h[hi]))
    return out


def _octant_box(a, b, c):
    a, b, c = np.minimum(a, 1.0), np.minimum(b, 1.0), np.minimum(c, 1.0)
    g2 = 1.0 - a * a - b * b
    z0 = np.minimum(c, np.sqrt(np.clip(g2, 0.0, None)))
    v = (a * b * z0 + (_t_integral(a, c) - _t_integral(a, z0)) + (_t_integral(b, c) - _t_integral(b, z0))
         - 0.25 * np.pi * (_cubic(c) - _cubic(z0)))
    return np.where((a > 0) & (b > 0) & (c > 0), v, 0.0)


def sphere_box_volume(c, r, lo, hi):
    """Volumes of the spheres (centres c, n x 3; radii r) inside the box [lo, hi]."""
    u = [np.clip((np.asarray(lo)[None, :] - c) / r[:, None], -1, 1),
         np.clip((np.asarray(hi)[None, :] - c) / r[:, None], -1, 1)]
    v = np.zeros(len(r))
    for corner in range(8):
        ix, iy, iz = corner & 1, (corner >> 1) & 1, (corner >> 2) & 1
        sign = 1.0 if (ix + iy + iz) % 2 == 1 else -1.0
        a, b, cc = u[ix][:, 0], u[iy][:, 1], u[iz][:, 2]
        s = np.sign(a) * np.sign(b) * np.sign(cc)
        v += sign * s * _octant_box(np.abs(a), np.abs(b), np.abs(cc))
    return np.clip(v, 0.0, None) * r ** 3


def profile(p, dz, x_interior=None, y_interior=None):
    """Slice bottoms, porosities and particle counts; the interior used."""
    x, r, box = p["x"], p["r"], p["box"]
    d = 2.0 * float(r.max())
    xi = x_interior or (box[0] + d, box[1] - d)
    yi = y_interior or (box[2] + d, box[3] - d)
    if not (xi[1] > xi[0] and yi[1] > yi[0]):
        raise SystemExit("the interior is empty: give a wider --x-interior / --y-interior")
    n = max(1, int(np.floor((p["top"] - p["base"]) / dz + 1e-9)))
    z0 = p["base"] + dz * np.arange(n)
    # Spheres wholly inside the interior in x and y need only the caps; the others the exact
    # sphere-box volume.
    near = ((x[:, 0] + r > xi[0]) & (x[:, 0] - r < xi[1]) & (x[:, 1] + r > yi[0]) & (x[:, 1] - r < yi[1]))
    c, rr = x[near], r[near]
    within = ((c[:, 0] - rr >= xi[0]) & (c[:, 0] + rr <= xi[1]) & (c[:, 1] - rr >= yi[0])
              & (c[:, 1] + rr <= yi[1]))
    bottom = c[:, 2] - rr
    area = (xi[1] - xi[0]) * (yi[1] - yi[0])
    por, count = np.empty(n), np.empty(n, dtype=int)
    for k, z in enumerate(z0):
        touch = (c[:, 2] + rr > z) & (c[:, 2] - rr < z + dz)
        inner, edge = touch & within, touch & ~within
        v = (cap_below(rr[inner], z + dz - bottom[inner]) - cap_below(rr[inner], z - bottom[inner])).sum()
        if edge.any():
            v += sphere_box_volume(c[edge], rr[edge], [xi[0], yi[0], z], [xi[1], yi[1], z + dz]).sum()
        por[k] = 1.0 - v / (area * dz)
        count[k] = int(np.count_nonzero(touch))
    return z0, por, count, (xi, yi)


def slab_porosity(p, z0, z1, xi, yi):
    """The porosity of one slab [z0, z1] of the interior."""
    q = dict(p, base=z0, top=z1)
    return profile(q, z1 - z0, xi, yi)[1][0]


def sheet_slabs(p, w, xi, yi, levels=None):
    """For each sheet level: (level, porosity of the slab w under its bottom face, of the slab w
    over its top face)."""
    h = 0.5 * p["rib_thickness"]
    return [(z, slab_porosity(p, z - h - w, z - h, xi, yi), slab_porosity(p, z + h, z + h + w, xi, yi))
            for z in (p["levels"] if levels is None else levels)]


def slice_of(z0, dz, z):
    k = int(np.floor((z - z0[0]) / dz + 1e-9))
    return min(max(k, 0), len(z0) - 1)


def parse_pair(s):
    v = [float(t) for t in s.split(",")]
    if len(v) != 2:
        raise argparse.ArgumentTypeError("give LO,HI")
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("packing")
    ap.add_argument("--slice", type=float, default=0.01, help="slice thickness (m), default 0.01")
    ap.add_argument("--x-interior", type=parse_pair, help="x0,x1 (m); default: one largest diameter inside the box")
    ap.add_argument("--y-interior", type=parse_pair, help="y0,y1 (m); default: one largest diameter inside the box")
    ap.add_argument("--against", help="a second packing (e.g. the unreinforced one) to compare with")
    ap.add_argument("--at", type=float, nargs="*", default=[], help="print the slices holding these heights (m)")
    ap.add_argument("--csv", help="write the profile to this CSV file")
    ap.add_argument("--sheet-slabs", type=float, metavar="W",
                    help="also the slabs W thick under each sheet's bottom face and over its top face (m)")
    ap.add_argument("--max-diff", type=float, metavar="TOL",
                    help="with --sheet-slabs and --against: exit 1 unless every sheet slab is within TOL "
                         "of the other packing's at the same heights")
    a = ap.parse_args()
    if a.slice <= 0:
        raise SystemExit("--slice must be > 0")
    p = read_packing(a.packing)
    z0, por, count, (xi, yi) = profile(p, a.slice, a.x_interior, a.y_interior)
    ref = None
    if a.against:
        q = read_packing(a.against)
        if abs(q["base"] - p["base"]) > 1e-12:
            raise SystemExit("the two packings have different bases: their slices do not line up")
        rz, rpor, _, _ = profile(q, a.slice, xi, yi)
        m = min(len(rz), len(z0))
        ref = np.full(len(z0), np.nan)
        ref[:m] = rpor[:m]
    marks = [""] * len(z0)
    for lev in p["levels"]:
        marks[slice_of(z0, a.slice, lev)] = "<- sheet"
    print(f"# {a.packing}: {len(p['r'])} particles, base {p['base']:g} m, top {p['top']:g} m, "
          f"sheets at {', '.join(f'{v:g}' for v in p['levels']) or 'none'} m")
    print(f"# interior x {xi[0]:.4f}-{xi[1]:.4f} m, y {yi[0]:.4f}-{yi[1]:.4f} m, slices {a.slice * 1e3:g} mm"
          + (f"; against {a.against}" if a.against else ""))
    head = f"{'z_lo (mm)':>9} {'z_hi (mm)':>9} {'porosity':>9} {'grains':>7}"
    if ref is not None:
        head += f" {'against':>9} {'diff':>8}"
    print(head)
    for k in range(len(z0)):
        line = f"{z0[k] * 1e3:9.1f} {(z0[k] + a.slice) * 1e3:9.1f} {por[k]:9.4f} {count[k]:7d}"
        if ref is not None:
            line += f" {ref[k]:9.4f} {por[k] - ref[k]:+8.4f}"
        print(line + ("  " + marks[k] if marks[k] else ""))
    for z in a.at:
        k = slice_of(z0, a.slice, z)
        line = f"at z={z:g},lo={z0[k]:.4f},n={por[k]:.4f}"
        if ref is not None:
            line += f",ref={ref[k]:.4f},diff={por[k] - ref[k]:+.4f}"
        print(line)
    failed = []
    if a.sheet_slabs:
        mine = sheet_slabs(p, a.sheet_slabs, xi, yi)
        other = sheet_slabs(q, a.sheet_slabs, xi, yi, p["levels"]) if a.against else None
        for k, (z, below, above) in enumerate(mine):
            for side, v, ref in (("under", below, other[k][1] if other else None),
                                 ("over", above, other[k][2] if other else None)):
                line = f"sheet {k} at z={z:g}: {side} its face ({a.sheet_slabs * 1e3:g} mm) porosity={v:.4f}"
                if ref is not None:
                    line += f" against={ref:.4f} diff={v - ref:+.4f}"
                    if a.max_diff is not None and abs(v - ref) > a.max_diff:
                        failed.append(f"sheet {k} {side}: {v - ref:+.4f}")
                print(line)
    if a.csv:
        with open(a.csv, "w") as f:
            f.write(f"# {a.packing}; interior x {xi[0]:.6g}-{xi[1]:.6g} m, y {yi[0]:.6g}-{yi[1]:.6g} m\n")
            f.write("z_lo (m),z_hi (m),porosity (-),grains (-),sheet (-)"
                    + (",against (-),diff (-)" if ref is not None else "") + "\n")
            for k in range(len(z0)):
                row = f"{z0[k]:.6g},{z0[k] + a.slice:.6g},{por[k]:.6f},{count[k]},{int(bool(marks[k]))}"
                if ref is not None:
                    row += f",{ref[k]:.6f},{por[k] - ref[k]:.6f}"
                f.write(row + "\n")
    if failed:
        print(f"FAILED: beyond {a.max_diff:g} of {a.against}: " + "; ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

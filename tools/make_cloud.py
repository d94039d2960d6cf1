#!/usr/bin/env python3
"""Write a loose cloud of non-overlapping spheres (random sequential addition, O(N) with a cell
hash) for demos: radii from a normal distribution truncated to mean +- 2 SD (the
footing sand of the paper's studies, mean diameter 10.2 mm, SD 2.0 mm by default).

Usage: make_cloud.py OUT N xlo xhi ylo yhi zlo zhi [--mean-d 0.0102] [--sd-d 0.002] [--seed 1]
"""
import argparse
import math
import random

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("out")
ap.add_argument("n", type=int)
ap.add_argument("box", type=float, nargs=6)
ap.add_argument("--mean-d", type=float, default=0.0102)
ap.add_argument("--sd-d", type=float, default=0.002)
ap.add_argument("--seed", type=int, default=1)
a = ap.parse_args()
xlo, xhi, ylo, yhi, zlo, zhi = a.box
rng = random.Random(a.seed)
rmax = 0.5 * (a.mean_d + 2 * a.sd_d)
h = 2 * rmax
cells = {}
pts = []
attempts = 0
while len(pts) < a.n and attempts < 200 * a.n:
    attempts += 1
    d = rng.gauss(a.mean_d, a.sd_d)
    if abs(d - a.mean_d) > 2 * a.sd_d:
        continue
    r = 0.5 * d
    p = (rng.uniform(xlo + r, xhi - r), rng.uniform(ylo + r, yhi - r), rng.uniform(zlo + r, zhi - r))
    c = tuple(int(math.floor(p[k] / h)) for k in range(3))
    ok = True
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for q in cells.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                    if math.dist(p, q[:3]) < r + q[3]:
                        ok = False
                        break
                if not ok:
                    break
            if not ok:
                break
        if not ok:
            break
    if ok:
        q = (p[0], p[1], p[2], r)
        cells.setdefault(c, []).append(q)
        pts.append(q)
if len(pts) < a.n:
    raise SystemExit("only %d of %d spheres fit in the box" % (len(pts), a.n))
with open(a.out, "w") as f:
    f.write("# %d spheres, random sequential addition in %s, seed %d (tools/make_cloud.py)\n"
            % (a.n, " ".join("%g" % v for v in a.box), a.seed))
    f.write("# columns: x y z r\n")
    for p in pts:
        f.write("%.9e %.9e %.9e %.9e\n" % p)

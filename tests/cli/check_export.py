#!/usr/bin/env python3
"""Checks where the particles of an export file (-dem_export_file: 'id x y z r ...') lie.
Usage: check_export.py FILE [--outside xlo,xhi,ylo,yhi,zlo,zhi]... [--inside xlo,xhi,ylo,yhi,zlo,zhi]
                             [--tolerance t] [--min-count n]
  --outside: no sphere reaches into the box by more than t x its radius (a rigid body's volume);
  --inside: every sphere lies in the box but for t x its radius (a container's inside).
Prints the worst penetration found for each box."""
import sys


def box_of(text):
    v = [float(s) for s in text.split(",")]
    if len(v) != 6:
        sys.exit(f"FAIL: a box needs 6 values, got {text}")
    return v


args = sys.argv[1:]
path, outside, inside, tol, min_count = args[0], [], [], 0.1, 1
k = 1
while k < len(args):
    if args[k] == "--outside":
        outside.append(box_of(args[k + 1]))
    elif args[k] == "--inside":
        inside.append(box_of(args[k + 1]))
    elif args[k] == "--tolerance":
        tol = float(args[k + 1])
    elif args[k] == "--min-count":
        min_count = int(args[k + 1])
    else:
        sys.exit(f"FAIL: unknown argument {args[k]}")
    k += 2
particles = []
with open(path) as f:
    for line in f:
        if line.startswith("#") or not line.strip():
            continue
        c = line.split()
        particles.append((int(c[0]), float(c[1]), float(c[2]), float(c[3]), float(c[4])))
status = 0
if len(particles) < min_count:
    print(f"FAIL: {len(particles)} particles, expected at least {min_count}")
    status = 1
for b in outside:
    # Depth of a sphere into the box: how far its surface passes the nearest face inwards.
    worst, who = -1.0, None
    for pid, x, y, z, r in particles:
        depth = min(x + r - b[0], b[1] - (x - r), y + r - b[2], b[3] - (y - r), z + r - b[4], b[5] - (z - r))
        if depth / r > worst:
            worst, who = depth / r, pid
    ok = worst <= tol
    status |= not ok
    print(f"{'ok' if ok else 'FAIL'}: outside {b}: deepest particle {who} reaches {worst:.3g} r in (tolerance {tol} r)")
for b in inside:
    worst, who = -1.0, None
    for pid, x, y, z, r in particles:
        out = max(b[0] - (x - r), (x + r) - b[1], b[2] - (y - r), (y + r) - b[3], b[4] - (z - r), (z + r) - b[5])
        if out / r > worst:
            worst, who = out / r, pid
    ok = worst <= tol
    status |= not ok
    print(f"{'ok' if ok else 'FAIL'}: inside {b}: particle {who} sticks out by {worst:.3g} r (tolerance {tol} r)")
print(f"{len(particles)} particles in {path}")
sys.exit(status)

#!/usr/bin/env python3
"""Writes the first N spheres of a bed file as a LAMMPS / LIGGGHTS data file for
tools/peer/bench.liggghts.

The bed is fedem's plain particle text (x y z r per line, SI units, '#' comments; a .gz file is
read through gzip), sorted by height so that its first N lines are a settled bed of N spheres.
The data file is for atom_style granular: "id type diameter density x y z" per atom, density
2650 kg/m^3 (Table 1), every sphere of type 1 (type 2 is declared for the walls' material). The
box is the benchmark's, 1.1 m x 0.3 m, 5 cm above the highest sphere.
Usage: bed_to_data.py BED N OUT.data"""
import gzip
import sys

bed, n, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
spheres = []
with (gzip.open if bed.endswith(".gz") else open)(bed, "rt") as f:
    for line in f:
        line = line.split("#", 1)[0].split()
        if not line:
            continue
        if len(line) < 4:
            sys.exit(f"bed_to_data.py: {bed}: a line with {len(line)} numbers, expected x y z r")
        spheres.append(tuple(float(v) for v in line[:4]))
        if len(spheres) == n:
            break
if len(spheres) < n:
    sys.exit(f"bed_to_data.py: {bed} has {len(spheres)} spheres, {n} requested")
top = max(z + r for _, _, z, r in spheres) + 0.05
with open(out, "w") as f:
    f.write(f"LIGGGHTS data: the first {n} spheres of {bed}\n\n{n} atoms\n2 atom types\n\n")
    f.write(f"0.0 1.1 xlo xhi\n0.0 0.3 ylo yhi\n0.0 {top:.6f} zlo zhi\n\nAtoms\n\n")
    for k, (x, y, z, r) in enumerate(spheres, 1):
        f.write(f"{k} 1 {2 * r:.9e} 2650.0 {x:.9e} {y:.9e} {z:.9e}\n")

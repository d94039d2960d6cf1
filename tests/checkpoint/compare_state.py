#!/usr/bin/env python3
"""Compares the DEM state of two fedem checkpoints bit for bit: every dataset and attribute of the
'dem' group. Without --same-ranks the decomposition (slab bounds, rank count, the largest slab
imbalance seen) may differ. Fails (exit 3) without h5py (tools/setup.sh installs python3-h5py).
Usage: compare_state.py A.h5 B.h5 [--same-ranks]"""
import sys

try:
    import h5py
except ImportError:
    print("compare_state: FAILED, no h5py: install python3-h5py (tools/setup.sh does)")
    sys.exit(3)  # common.sh: not compared, a failure of its own

a, b = h5py.File(sys.argv[1], "r")["dem"], h5py.File(sys.argv[2], "r")["dem"]
same_ranks = "--same-ranks" in sys.argv[3:]
decomposition = set() if same_ranks else {"slab_bounds", "ranks", "max_imbalance"}
bad = []
for name in sorted(set(a) | set(b)):
    if name in decomposition:
        continue
    if name not in a or name not in b:
        bad.append(f"dataset {name} in one file only")
    elif a[name].shape != b[name].shape or a[name][()].tobytes() != b[name][()].tobytes():
        bad.append(f"dataset {name} differs")
for name in sorted(set(a.attrs) | set(b.attrs)):
    if name not in decomposition and (name not in a.attrs or name not in b.attrs or a.attrs[name] != b.attrs[name]):
        bad.append(f"attribute {name}: {a.attrs.get(name)} vs {b.attrs.get(name)}")
for line in bad:
    print(line)
sys.exit(1 if bad else 0)

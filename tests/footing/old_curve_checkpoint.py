#!/usr/bin/env python3
"""Rewrites a footing checkpoint's curve as a fedem before the curve's step columns wrote it: each
row of the study's "curve" series loses its last six numbers (the step, the step it started from,
the held rule's measures) and curve_width becomes 10. (Such a fedem never went back to a held state: give a
checkpoint from before the run's first failed increment.) The
datasets' checksums are recomputed as io/checkpoint.cpp computes them (a sum over rows of a
splitmix64 chain of the row index and the row's 8-byte words).

Usage: old_curve_checkpoint.py IN.h5 OUT.h5
"""
import shutil
import sys

import h5py
import numpy as np

M = (1 << 64) - 1


def mix64(z):
    z = (z + 0x9E3779B97F4A7C15) & M
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    return z ^ (z >> 31)


def checksum(values):
    """Rows of one double each (the study's series and scalars are 1-D)."""
    total = 0
    for r, word in enumerate(np.asarray(values, dtype="<f8").view("<u8")):
        h = mix64(r ^ 0x632BE59BD9B4E019)
        total = (total + mix64(h ^ int(word))) & M
    return np.int64(np.uint64(total).view(np.int64))


def rewrite(f, path, values):
    old = f[path].attrs["checksum"]
    assert checksum(f[path][:]) == old, f"{path}: the checksum replica does not match the file's"
    del f[path]
    f.create_dataset(path, data=np.asarray(values, dtype="<f8"))
    f[path].attrs["checksum"] = checksum(values)


def main():
    src, dst = sys.argv[1:3]
    shutil.copyfile(src, dst)
    with h5py.File(dst, "r+") as f:
        g = f["footing"]
        names = g.attrs["scalars"].decode().split() if isinstance(g.attrs["scalars"], bytes) else g.attrs["scalars"].split()
        scalars = g["scalar_values"][:].copy()
        k = names.index("curve_width")
        assert scalars[k] == 16, f"curve_width {scalars[k]}, expected 16"
        curve = g["curve"][:].reshape(-1, 16)
        scalars[k] = 10
        rewrite(f, "footing/curve", curve[:, :10].ravel())
        rewrite(f, "footing/scalar_values", scalars)
    print(f"{dst}: {len(curve)} rows of 10 numbers (steps {', '.join(str(int(s)) for s in curve[:, 10])} dropped)")


if __name__ == "__main__":
    main()

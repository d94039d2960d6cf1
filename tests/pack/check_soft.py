#!/usr/bin/env python3
"""A packing made with softer contacts (-pack_young) against the same packing at the run's
stiffness: the same sample, in fewer steps, saved with the run's step.

- interior porosity within 0.01 and each diagonal of the fabric tensor within 0.02 of the stiff
  packing's. Over the seeds 1-3 of this 955-grain sample the stiff packings' diagonals spread by
  up to 0.017 (xx 0.327-0.333, yy 0.316-0.331) and the soft ones' interior porosity is 0.0007 to
  0.0072 lower (0.3591 / 0.3555 / 0.3564 against 0.3581 / 0.3594 / 0.3636: the deeper overlaps);
  at demo scale (inputs/shear-demo.opts, 5,600 grains) the two differ by 0.0007 and 0.003
  (docs/results/pack-soft/);
- the packing stages took fewer than 0.4 x the stiff one's steps (sqrt(20) = 4.5 x longer steps
  at E / 20);
- both packing files carry the same time step, the run's P-wave step (a study reading the file
  starts with it, not with the softer packing's).

Usage: check_soft.py STIFF_OUT_DIR SOFT_OUT_DIR
"""
import json
import os
import sys

import h5py


def load(out):
    with open(os.path.join(out, "summary.json")) as f:
        r = json.load(f)["results"]
    with h5py.File(os.path.join(out, "packing.h5"), "r") as f:
        dt = float(f["dem"].attrs["dt"])
    steps = sum(s["steps"] for s in r["stages"].values())
    return r, dt, steps


def main():
    (a, dt_a, steps_a), (b, dt_b, steps_b) = load(sys.argv[1]), load(sys.argv[2])
    bad = []
    dn = abs(a["porosity_interior"] - b["porosity_interior"])
    print(f"interior porosity {a['porosity_interior']:.4f} (stiff) against {b['porosity_interior']:.4f} (soft)")
    if dn > 0.01:
        bad.append(f"interior porosity differs by {dn:.4f} (> 0.01)")
    for k, name in ((0, "xx"), (4, "yy"), (8, "zz")):
        d = abs(a["fabric"][k] - b["fabric"][k])
        print(f"fabric {name} {a['fabric'][k]:.4f} against {b['fabric'][k]:.4f}")
        if d > 0.02:
            bad.append(f"fabric {name} differs by {d:.4f} (> 0.02)")
    print(f"packing steps {steps_a} against {steps_b}; file time step {dt_a:.6e} against {dt_b:.6e} s")
    if not steps_b < 0.4 * steps_a:
        bad.append(f"the soft packing took {steps_b} steps, not fewer than 0.4 x {steps_a}")
    if dt_a != dt_b:
        bad.append(f"the soft packing's file carries the step {dt_b!r} s, not the run's {dt_a!r}")
    for m in bad:
        print("FAIL:", m)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

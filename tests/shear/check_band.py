"""The shear band in the last particle snapshot of a direct-shear run (the displacement and
rotation since the shearing began): the upper half's grains have moved along +x well beyond the
lower half's, and the grains about the shear plane have turned about +y (the sense of the shear:
the upper half moving along +x over the lower), by more than about the other horizontal axis.

usage: check_band.py RUN_DIR SHEAR_PLANE_Z TRAVEL BAND_HALF_WIDTH (m)"""
import glob
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

run, plane, travel, half = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
last = sorted(glob.glob(run + "/particles_*.h5"))[-1]
with h5py.File(last, "r") as f:
    x, u, rot = f["position"][:], f["displacement"][:], f["rotation"][:]
names = {a.get("Name") for a in ET.parse(run + "/particles.xdmf").iter("Attribute")}
z = x[:, 2]
upper, lower = z > plane + half, z < plane - half
band = np.abs(z - plane) <= half
du = u[upper, 0].mean() - u[lower, 0].mean()
ry, rx = rot[band, 1].mean(), rot[band, 0].mean()
print(f"{last}: upper minus lower x displacement {1e3 * du:.3f} mm of {1e3 * travel:.3f} mm travel; "
      f"band ({band.sum()} grains) mean rotation about y {ry:.4f} rad, about x {rx:.4f} rad; "
      f"XDMF fields {sorted(names)}")
ok = True
for good, what in [("rotation" in names and "displacement" in names, "the XDMF lists rotation and displacement"),
                   (du > 0.3 * travel, "the upper half moved more than 0.3 x travel beyond the lower"),
                   (ry > 0.01, "the band turned about +y by more than 0.01 rad"),
                   (ry > 2 * abs(rx), "about y more than twice about x")]:
    if not good:
        print("FAILED:", what)
        ok = False
sys.exit(0 if ok else 1)

#!/usr/bin/env python3
"""Checks an FE snapshot of the geogrid tension deck as ParaView would read it: the XDMF file
parses, every DataItem names an HDF5 dataset of the stated shape and precision, the connectivity
indexes the node rows, bricks are positively oriented, the grip moved by strain x grip length, and
summary.json reports both stiffness measures, within 2 % / 1 % of E A/pitch. Needs h5py and numpy (tools/setup.sh installs them): without,
it fails.
Usage: check_fe_output.py OUT_DIR [--no-stiffness]"""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"check_fe_output: FAILED, {e}: install python3-h5py and python3-numpy (tools/setup.sh does)")
    sys.exit(1)


def main(out: Path) -> None:
    summary = json.loads((out / "summary.json").read_text())["results"]
    for key in ("secant_stiffness_kN_per_m", "rib_secant_stiffness_kN_per_m", "expected_stiffness_kN_per_m"):
        assert key in summary, f"summary.json has no {key}"
    # The deck's own mesh meets the requirement (grip to grip within 2 % of E A/pitch); a run with
    # the paper's mesh overridden does not (+5.1 %), so pass --no-stiffness for that one.
    if "--no-stiffness" not in sys.argv:
        assert abs(summary["stiffness_error"]) < 0.02, f"grip-to-grip stiffness {summary['stiffness_error']:+.2%}"
        assert abs(summary["rib_stiffness_error"]) < 0.01, f"rib-gauge stiffness {summary['rib_stiffness_error']:+.2%}"
    grids = [g for g in ET.parse(out / "geogrid.xdmf").getroot().iter("Grid") if g.get("GridType") == "Uniform"]
    assert grids, "no snapshot in geogrid.xdmf"
    for grid in grids:
        data = {}
        for item in grid.iter("DataItem"):
            file, path = item.text.strip().split(":")
            dims = tuple(int(v) for v in item.get("Dimensions").split())
            with h5py.File(out / file, "r") as h5:
                d = h5[path]
                assert d.shape == dims, f"{path}: {d.shape} in the file, {dims} in the XDMF"
                assert d.dtype.itemsize == int(item.get("Precision")), f"{path}: precision"
                data[path.lstrip("/")] = d[()]
        conn, pos, disp = data["connectivity"], data["node_position"], data["displacement"]
        assert conn.min() == 0 and conn.max() == len(pos) - 1, "connectivity does not index the node rows"
        a, b, c = (pos[conn[:, k]] - pos[conn[:, 0]] for k in (1, 3, 4))
        assert (np.einsum("ij,ij->i", np.cross(a, b), c) > 0).all(), "a brick is inverted"
        stretch = summary["strain"] * summary["grip_length_m"]
        grip = pos[:, 0] > pos[:, 0].max() - 1e-9
        assert np.allclose(disp[grip, 0], stretch, rtol=1e-12, atol=0), "the grip did not move by the stretch"
        assert np.isfinite(data["sxx"]).all() and np.isfinite(data["von_mises"]).all()
        assert data["sxx"].max() > 0.5 * 1.4e9 * summary["strain"], "Sxx is not the ribs' tension"
    print(f"check_fe_output: {len(grids)} snapshot(s) in {out} readable and consistent")


if __name__ == "__main__":
    main(Path(sys.argv[1]))

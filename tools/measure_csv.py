"""Reading fedem's measurement CSV files (the -measure_* options): '#' comment lines, then a
header whose columns carry their units, e.g. "s_zz (Pa)", then rows of numbers."""
import numpy as np


def read(path):
    """Returns (columns, comments): columns maps the bare column name ("s_zz") to a numpy array,
    comments is the list of '#' lines without the '#'."""
    comments, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            if line.startswith("#"):
                comments.append(line[1:].strip())
            elif header is None:
                header = [h.split(" (")[0] for h in line.split(",")]
            else:
                rows.append([float(v) for v in line.split(",")])
    if header is None:
        raise SystemExit(f"{path}: no header line")
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    return {name: data[:, k] for k, name in enumerate(header)}, comments


def stage_file(label):
    """The part of a file name that a stage label gives (as fedem's stage_file_name)."""
    ok = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")
    s = "".join(c if c in ok else "_" for c in label)
    return s or "_"

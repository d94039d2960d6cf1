#!/usr/bin/env bash
# Every -measure_* output of the plain DEM study is the same at np = 1, 2 and 3: the CSV files byte
# for byte, the displacement files' datasets bit for bit (with h5py: without it the test fails),
# and every XDMF file parses and names HDF5 files that exist.
# Usage: measure_rank_invariance.sh FEDEM MPIEXEC OUTDIR PYTHON NP... -- fedem options...
set -euo pipefail
fedem=$1 mpiexec=$2 out=$3 python=$4
shift 4
nps=()
while [ "$1" != "--" ]; do nps+=("$1"); shift; done
shift
rm -rf "$out"
mkdir -p "$out"
for np in "${nps[@]}"; do
  "$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$out/np$np" > "$out/np$np.log" 2>&1 ||
    { cat "$out/np$np.log"; exit 1; }
done
ref=$out/np${nps[0]}
status=0
csvs=$(cd "$ref" && ls *.csv)
[ -n "$csvs" ] || { echo "FAIL: no CSV written"; exit 1; }
for np in "${nps[@]:1}"; do
  for f in $csvs; do
    if ! cmp -s "$ref/$f" "$out/np$np/$f"; then
      echo "FAIL: np=$np $f differs from np=${nps[0]}: $(cmp "$ref/$f" "$out/np$np/$f" | head -1)"
      status=1
    fi
  done
done
[ $status -eq 0 ] && echo "the $(echo $csvs | wc -w) CSV files are byte-identical at np = ${nps[*]}"
"$python" - "$out" "${nps[@]}" <<'PY' || status=1
import glob, os, sys
import xml.etree.ElementTree as ET
out, nps = sys.argv[1], sys.argv[2:]
bad = 0
for np in nps:
    for x in glob.glob(os.path.join(out, "np" + np, "*.xdmf")):
        for item in ET.parse(x).getroot().iter("DataItem"):
            h5 = os.path.join(os.path.dirname(x), item.text.strip().split(":")[0])
            if not os.path.exists(h5):
                print(f"FAIL: {x} names {h5}, which does not exist"); bad = 1
try:
    import h5py
    import numpy as np_
except ImportError:
    print("FAIL: no h5py/numpy (install python3-h5py; tools/setup.sh does): the displacement datasets were not compared")
    sys.exit(1)
ref = os.path.join(out, "np" + nps[0])
for name in sorted(glob.glob(os.path.join(ref, "displacement_*.h5"))):
    with h5py.File(name) as a:
        for np in nps[1:]:
            with h5py.File(name.replace(ref, os.path.join(out, "np" + np))) as b:
                for ds in ("id", "radius", "position", "reference_position", "displacement", "rotation"):
                    if a[ds].shape != b[ds].shape or a[ds][...].tobytes() != b[ds][...].tobytes():
                        print(f"FAIL: np={np} {os.path.basename(name)}:{ds} differs"); bad = 1
        print(f"{os.path.basename(name)}: {a['id'].shape[0]} particles, datasets identical at np = {' '.join(nps)}")
sys.exit(bad)
PY
exit $status

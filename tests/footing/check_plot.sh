#!/usr/bin/env bash
# tools/plot_footing.py reads the fixture's runs and writes its PNG files (fails when PYTHON has
# no matplotlib or h5py, which tools/setup.sh installs); the sheet's largest downward displacement it reads from the
# field file of the 20 kPa increment is the one geogrid_profiles.csv recorded for it.
# Usage: check_plot.sh PYTHON TOOLS_DIR PNG_DIR RUN_DIR...
set -euo pipefail
python=$1 tools=$2 png=$3
shift 3
"$python" -c "import matplotlib, numpy, h5py" 2>/dev/null ||
  { echo "FAIL: $python has no matplotlib/numpy/h5py (Debian: python3-matplotlib python3-h5py; tools/setup.sh installs them)"; exit 1; }
rm -rf "$png"
runs=()
for d in "$@"; do [ -f "$d/load_settlement.csv" ] && runs+=("$d"); done
"$python" "$tools/plot_footing.py" "${runs[@]}" -o "$png" --field-pressure 20 | tee "$png.log"
for f in footing_load_settlement footing_geogrid footing_geogrid_along_x; do
  [ -s "$png/$f.png" ] || { echo "FAIL: $png/$f.png was not written"; exit 1; }
  "$python" -c "import matplotlib.image as m, sys; a = m.imread(sys.argv[1]); assert a.shape[0] > 200 and a.shape[1] > 200, a.shape" "$png/$f.png"
done
# The table's first row "  N = 1 (np1)  geogrid_<step>.h5  <largest mm> <half-width> <Sxx>"
# against the profiles' row "20,0,<largest mm>,...".
got=$(awk '{for (i = 1; i < NF; i++) if ($i ~ /^geogrid_[0-9]+[.]h5$/) {print $(i + 1); exit}}' "$png.log")
want=$(awk -F, '$1 == "20" && $2 == "0" {print $3; exit}' "${runs[0]}/geogrid_profiles.csv")
[ -n "$got" ] && [ -n "$want" ] || { echo "FAIL: no largest displacement in the table ($got) or the profiles ($want)"; exit 1; }
"$python" -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if abs(a - b) <= 1e-4 * abs(b) else 1)" "$got" "$want" \
  || { echo "FAIL: the field file's largest displacement $got mm is not the profiles' $want mm"; exit 1; }
echo "OK: 3 PNG files from ${#runs[@]} run(s); largest displacement at 20 kPa $got mm, as recorded"

#!/usr/bin/env bash
# tools/plot_footing.py reads the fixture's runs and writes its PNG files (skipped, exit 77, when
# PYTHON has no matplotlib).
# Usage: check_plot.sh PYTHON TOOLS_DIR PNG_DIR RUN_DIR...
set -euo pipefail
python=$1 tools=$2 png=$3
shift 3
"$python" -c "import matplotlib, numpy" 2>/dev/null || { echo "SKIP: $python has no matplotlib/numpy"; exit 77; }
rm -rf "$png"
runs=()
for d in "$@"; do [ -f "$d/load_settlement.csv" ] && runs+=("$d"); done
"$python" "$tools/plot_footing.py" "${runs[@]}" -o "$png"
for f in footing_load_settlement footing_geogrid; do
  [ -s "$png/$f.png" ] || { echo "FAIL: $png/$f.png was not written"; exit 1; }
  "$python" -c "import matplotlib.image as m, sys; a = m.imread(sys.argv[1]); assert a.shape[0] > 200 and a.shape[1] > 200, a.shape" "$png/$f.png"
done
echo "OK: 2 PNG files from ${#runs[@]} run(s)"

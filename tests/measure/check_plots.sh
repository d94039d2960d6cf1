#!/usr/bin/env bash
# The plotting tools read a run's measurement files and write their PNGs (fails when PYTHON has no
# matplotlib, which tools/setup.sh installs).
# Usage: check_plots.sh PYTHON TOOLS_DIR RUN_DIR
set -euo pipefail
python=$1 tools=$2 run=$3
"$python" -c "import matplotlib, numpy" 2>/dev/null ||
  { echo "FAIL: $python has no matplotlib/numpy (Debian: python3-matplotlib; tools/setup.sh installs it)"; exit 1; }
rm -f "$run"/*.png
"$python" "$tools/plot_fabric.py" "$run" initial
"$python" "$tools/plot_fabric.py" "$run" final
"$python" "$tools/plot_fields.py" "$run" final --change-from initial
for f in rose_initial rose_final stress_final stress_profile_final porosity_final porosity_change_initial_to_final; do
  [ -s "$run/$f.png" ] || { echo "FAIL: $run/$f.png was not written"; exit 1; }
done
echo "OK: 6 PNG files"

#!/usr/bin/env bash
# tools/footing_mechanism.py on the fixture's run: in every increment after the first, the grains
# touching the footing's base moved down with it (between half and 1.1 times its settlement
# during the increment: they follow the rough base, less the few that slid off its edges), and
# the figure is written. Snapshots taken for the wrong rows fail it.
# Fails when PYTHON has no matplotlib or h5py (dependencies: tools/setup.sh installs them).
# Usage: check_mechanism.sh PYTHON TOOLS_DIR RUN_DIR WORK_DIR
set -euo pipefail
python=$1 tools=$2 run=$3 work=$4
"$python" -c "import matplotlib, numpy, h5py" 2>/dev/null ||
  { echo "FAIL: $python has no matplotlib/numpy/h5py (Debian: python3-matplotlib python3-h5py; tools/setup.sh installs them)"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
n=0
# Not the first increment: its grains' displacements count from the footing's placement and so
# include the seating, which the settlement of the curve does not.
for q in $(awk -F, 'NR > 3 {print $1}' "$run/load_settlement.csv"); do
  "$python" "$tools/footing_mechanism.py" "$run" --pressure "$q" -o "$work/mechanism_$q.png" | tee "$work/$q.log"
  [ -s "$work/mechanism_$q.png" ] || { echo "FAIL: $work/mechanism_$q.png was not written"; exit 1; }
  follow=$(sed -nE 's/.*grains touching the base: mean downward displacement ([0-9.eE+-]+) ds/\1/p' "$work/$q.log")
  [ -n "$follow" ] || { echo "FAIL: $q kPa: no line on the grains touching the base"; exit 1; }
  "$python" -c "import sys; sys.exit(0 if 0.5 <= float(sys.argv[1]) <= 1.1 else 1)" "$follow" \
    || { echo "FAIL: $q kPa: the grains touching the base moved $follow times the footing's settlement"; exit 1; }
  n=$((n + 1))
done
[ "$n" -ge 1 ] || { echo "FAIL: only $n increment(s) in $run"; exit 1; }
echo "OK: $n increments: the grains under the base followed the footing"

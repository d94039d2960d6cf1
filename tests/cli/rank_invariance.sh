#!/usr/bin/env bash
# Runs the same deck at several rank counts and requires bitwise-identical exported particles.
# Usage: rank_invariance.sh FEDEM MPIEXEC OUTDIR NP... -- fedem options...
set -euo pipefail
fedem=$1 mpiexec=$2 out=$3
shift 3
nps=()
while [ "$1" != "--" ]; do nps+=("$1"); shift; done
shift
rm -rf "$out"
mkdir -p "$out"
for np in "${nps[@]}"; do
  "$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$out/np$np" -dem_export_file "$out/np$np.txt" > "$out/np$np.log"
done
ref="$out/np${nps[0]}.txt"
status=0
for np in "${nps[@]:1}"; do
  if cmp -s "$ref" "$out/np$np.txt"; then
    echo "np=$np: final particles bitwise identical to np=${nps[0]}"
  else
    echo "np=$np: final particles DIFFER from np=${nps[0]}: $(cmp "$ref" "$out/np$np.txt" | head -1)"
    status=1
  fi
done
exit $status

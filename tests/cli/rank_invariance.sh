#!/usr/bin/env bash
# Runs the same deck at several rank counts and requires bitwise-identical exported particles.
# Usage: [REFERENCE=file] rank_invariance.sh FEDEM MPIEXEC OUTDIR NP... -- fedem options...
# With REFERENCE (an export file, e.g. the pack run's, whose packing the runs start from), every
# rank count is compared with it instead of the first, ignoring the '#' header lines (step, time).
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
ref="$out/np${nps[0]}.txt" others=("${nps[@]:1}") what="np=${nps[0]}"
if [ -n "${REFERENCE:-}" ]; then
  grep -v '^#' "$REFERENCE" > "$out/reference.txt"
  for np in "${nps[@]}"; do grep -v '^#' "$out/np$np.txt" > "$out/np$np.body" && mv "$out/np$np.body" "$out/np$np.txt"; done
  ref="$out/reference.txt" others=("${nps[@]}") what="$REFERENCE ($(wc -l < "$ref") particles)"
fi
status=0
for np in "${others[@]}"; do
  if cmp -s "$ref" "$out/np$np.txt"; then
    echo "np=$np: final particles bitwise identical to $what"
  else
    echo "np=$np: final particles DIFFER from $what: $(cmp "$ref" "$out/np$np.txt" | head -1)"
    status=1
  fi
done
exit $status

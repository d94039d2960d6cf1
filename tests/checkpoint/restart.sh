#!/usr/bin/env bash
# Resumes the reference run of FROM_NP ranks at NP ranks from its two checkpoints (no rebuild
# pending, a rebuild pending) to step 2,000: the final particles and the whole final DEM state
# must be bitwise those of the uninterrupted run.
# Usage: restart.sh FEDEM MPIEXEC WORK FROM_NP NP PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 from_np=$4 np=$5 python=$6
shift 7
ref=$work/np$from_np
dir=$work/np${from_np}_to_np$np
rm -rf "$dir"
mkdir -p "$dir"
same=()
[ "$from_np" = "$np" ] && same=(--same-ranks)
while read -r step file; do
  run "$np" "from_$step" "$@" -restart "$file" -checkpoint_every 2000
  grep -q "resuming $file at step $step " "$dir/from_$step.log" || fail "did not resume $file at step $step"
  same_export "$ref/full.txt" "$dir/from_$step.txt" "np=$from_np checkpoint of step $step resumed at np=$np"
  same_state "$ref/full/checkpoints/ckpt_000002000.h5" "$dir/from_$step/checkpoints/ckpt_000002000.h5" \
    "np=$from_np checkpoint of step $step resumed at np=$np" "${same[@]}"
  # summary.json counts this run's rebuilds: the final state's count less the resumed one's.
  "$python" -c 'import h5py, json, sys
m = json.load(open(sys.argv[1]))["results"]["neighbor_rebuilds"]
at = [int(h5py.File(f, "r")["dem"].attrs["rebuilds"]) for f in sys.argv[2:4]]
print(f"neighbor_rebuilds {m}; the state counted {at[0]} at the resumed step, {at[1]} at the end")
sys.exit(0 if 0 < m == at[1] - at[0] else 1)' "$dir/from_$step/summary.json" "$file" \
    "$dir/from_$step/checkpoints/ckpt_000002000.h5" \
    || fail "step $step: the resumed run's neighbor_rebuilds is not the rebuilds it made"
  echo "ok: the resumed run's summary counts its own rebuilds"
done < "$ref/cases"

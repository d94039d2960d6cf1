#!/usr/bin/env bash
# A checkpoint as the DEM study wrote it before it ran in stages (no group "study": the stage
# position) still resumes: the np = 2 reference run's checkpoint of step 1000 with that group
# deleted, resumed at np = 2 to step 2,000, ends bitwise where the uninterrupted run ends.
# Usage: old_format.sh FEDEM MPIEXEC WORK PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 python=$4
shift 5
dir=$work/old_format
rm -rf "$dir"
mkdir -p "$dir"
old=$dir/ckpt_000001000.h5
cp "$work/np2/full/checkpoints/ckpt_000001000.h5" "$old"
rc=0
"$python" - "$old" <<'PY' || rc=$?
import sys
try:
    import h5py
except ImportError:
    sys.exit(3)
with h5py.File(sys.argv[1], "r+") as f:
    del f["study"]
PY
[ $rc -eq 3 ] && fail "$python has no h5py (Debian: python3-h5py): no old-format checkpoint to resume"
[ $rc -eq 0 ] || fail "could not delete group 'study' from $old"
run 2 resumed "$@" -restart "$old"
grep -q "resuming $old at step 1000 " "$dir/resumed.log" || fail "did not resume $old at step 1000"
grep -q '^\[dem\] stage 0: final (resumed)$' "$dir/resumed.log" || fail "not resumed inside stage 0 (final)"
same_export "$work/np2/full.txt" "$dir/resumed.txt" "a checkpoint without a stage position resumed"

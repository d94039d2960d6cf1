#!/usr/bin/env bash
# A run killed (SIGKILL, every rank) half-way through writing its step-1,500 checkpoint: the
# step-1,000 checkpoint stays valid, "-restart DIR" resumes it, and the resumed run (same
# command, same out_dir) ends bitwise where the uninterrupted run ends.
# Usage: sigkill.sh FEDEM MPIEXEC WORK PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 python=$4
shift 5
dir=$work/sigkill
rm -rf "$dir"
mkdir -p "$dir"
ck=$dir/run/checkpoints
if FEDEM_TEST_CHECKPOINT_ABORT=1500 "$mpiexec" --oversubscribe -np 2 "$fedem" "$@" -checkpoint_every 500 \
  -out_dir "$dir/run" -dem_export_file "$dir/run.txt" > "$dir/killed.log" 2>&1; then
  fail "the run was not killed"
fi
[ -f "$ck/ckpt_000001000.h5" ] || fail "the step-1000 checkpoint is missing"
[ ! -e "$ck/ckpt_000001500.h5" ] || fail "a step-1500 checkpoint exists"
[ -f "$ck/ckpt_000001500.h5.tmp" ] || fail "no half-written step-1500 file: the hook did not fire"
echo "ok: killed while writing step 1500; ckpt_000001000.h5 kept, ckpt_000001500.h5.tmp left"
run 2 run "$@" -checkpoint_every 500 -restart "$ck"
grep -q "resuming $ck/ckpt_000001000.h5 at step 1000 " "$dir/run.log" || fail "did not resume step 1000"
same_export "$work/np2/full.txt" "$dir/run.txt" "resumed after SIGKILL"
same_state "$work/np2/full/checkpoints/ckpt_000002000.h5" "$ck/ckpt_000002000.h5" "resumed after SIGKILL" --same-ranks
[ -z "$(find "$ck" -name '*.tmp')" ] || fail "the half-written file was not cleaned up"

#!/usr/bin/env bash
# A coupled run (grains landing on the clamped geogrid strip of inputs/heap-on-geogrid.opts, an FE
# step every 10 DE steps) checkpointed at step CK_STEP (default 995), half-way through an FE
# interval, so that the checkpoint holds the partial reaction sums, the facet springs and the FE
# state; resumed at NP ranks (the same or another count) to step 2,000, its final particles must
# be bitwise those of the uninterrupted run at REF_NP ranks.
# Usage: [CK_STEP=N] coupled_restart.sh FEDEM MPIEXEC WORK REF_NP NP -- deck options...
set -u
fedem=$1 mpiexec=$2 work=$3 ref_np=$4 np=$5
shift 6
step=${CK_STEP:-995}
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
dir=$work/coupled_np${ref_np}_to_np$np
rm -rf "$dir"
mkdir -p "$dir"
"$mpiexec" --oversubscribe -np "$ref_np" "$fedem" "$@" -checkpoint_every "$step" -out_dir "$dir/ref" \
  -dem_export_file "$dir/ref.txt" > "$dir/ref.log" 2>&1 || { cat "$dir/ref.log"; fail "reference run"; }
ck=$dir/ref/checkpoints/ckpt_$(printf %09d "$step").h5
[ -f "$ck" ] || fail "no checkpoint at step $step"
grep -q "step $step: .*step 5 of an FE interval" "$dir/ref.log" || fail "the checkpoint is not half-way through an FE interval"
records=$(sed -n "s/.*step $step: .* \\([0-9]*\\) contact records.*/\\1/p" "$dir/ref.log")
[ "${records:-0}" -gt 50 ] || fail "only ${records:-0} contact records at step $step: the test needs grains in contact"
"$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -restart "$ck" -out_dir "$dir/re" -dem_export_file "$dir/re.txt" \
  > "$dir/re.log" 2>&1 || { cat "$dir/re.log"; fail "restart"; }
grep -q "resuming $ck at step $step .*DE step 5 of an FE interval" "$dir/re.log" || fail "did not resume half-way"
cmp -s "$dir/ref.txt" "$dir/re.txt" || fail "np=$ref_np run resumed at np=$np differs from the uninterrupted run"
grep "clamps carry" "$dir/ref.log" "$dir/re.log"
echo "OK: the np=$ref_np coupled run resumed at np=$np from step $step ($records contact records) is bitwise the same"

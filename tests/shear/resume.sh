#!/usr/bin/env bash
# The direct shear interrupted and resumed: a run at np 2 writes a checkpoint every EVERY steps; the
# last one written in the shear stage is resumed at np 1 and at np 2 into fresh directories. Each
# resumed run's shear.csv and its summary's angles must be the uninterrupted run's, byte for byte.
# Usage: resume.sh FEDEM MPIEXEC WORK EVERY -- deck options...
set -u
fedem=$1 mpiexec=$2 work=$3 every=$4
shift 5
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -np 2 "$fedem" "$@" -out_dir "$work/full" -checkpoint_every "$every" -checkpoint_keep 0 \
  > "$work/full.log" 2>&1 </dev/null || { tail -5 "$work/full.log"; fail "the uninterrupted run failed"; }
# The newest checkpoint whose stage is the shear (the log names each checkpoint's stage).
ckpt=$(grep -E '^\[checkpoint\] step [0-9]+: .*stage [0-9]+ \(shear\)' "$work/full.log" | tail -2 | head -1 |
  sed -E 's/^\[checkpoint\] step [0-9]+: ([^,]+),.*/\1/')
[ -n "$ckpt" ] && [ -f "$ckpt" ] || fail "no checkpoint written in the shear stage (see $work/full.log)"
echo "resuming $ckpt"
for np in 1 2; do
  "$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$work/np$np" -restart "$ckpt" \
    > "$work/np$np.log" 2>&1 </dev/null || { tail -5 "$work/np$np.log"; fail "the resumed run at np $np failed"; }
  grep -q "resuming $ckpt" "$work/np$np.log" || fail "np $np did not resume $ckpt"
  cmp "$work/full/shear.csv" "$work/np$np/shear.csv" || fail "np $np: shear.csv differs from the uninterrupted run's"
  for key in peak_friction_angle_deg residual_friction_angle_deg dilation_angle_deg; do
    a=$(grep -o "\"$key\": [^,}]*" "$work/full/summary.json") b=$(grep -o "\"$key\": [^,}]*" "$work/np$np/summary.json")
    [ -n "$a" ] && [ "$a" = "$b" ] || fail "np $np: $key '$b', the uninterrupted run's '$a'"
  done
  echo "ok: resumed at np $np, shear.csv and the angles are the uninterrupted run's ($(wc -l < "$work/full/shear.csv") lines)"
done

#!/usr/bin/env bash
# A packing with softer contacts (-pack_young) and a geogrid sheet, interrupted and resumed, is
# the same packing: the reference packs at np 1 with a checkpoint every 2500 steps; it is resumed
# at np 2 from the first checkpoint after the sheet was inserted (the packing's longer step must
# come back before the sheet's FE bodies take their interval from it, whatever -dem_dt says);
# both packing files must hold the same state bit for bit (compare_state.py), their step the
# run's -dem_dt.
# Usage: soft_resume.sh FEDEM MPIEXEC WORK PYTHON -- pack study options...
set -u
here=$(cd "$(dirname "$0")" && pwd)
fedem=$1 mpiexec=$2 work=$3 python=$4
shift 5
fail() {
  echo "FAIL: $*"
  exit 1
}
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -np 1 "$fedem" "$@" -out_dir "$work/ref" -checkpoint_every 2500 -checkpoint_keep 0 \
  > "$work/ref.log" 2>&1 </dev/null || {
  tail -20 "$work/ref.log"
  fail "the reference packing exited non-zero"
}
# "[checkpoint] step S: FILE, ...; stage K (label)": the first one in a stage after the sheet's.
sheet_stage=$(sed -nE 's/^\[pack\] stage ([0-9]+): geogrid 1 .*/\1/p' "$work/ref.log" | head -1)
[ -n "$sheet_stage" ] || fail "the reference packing inserted no sheet"
read -r step file < <(sed -nE 's/^\[checkpoint\] step ([0-9]+): ([^,]+), .*; stage ([0-9]+) .*/\1 \2 \3/p' "$work/ref.log" |
  awk -v s="$sheet_stage" '$3 > s {print $1, $2; exit}') || true
[ -n "${step:-}" ] || fail "no checkpoint after the sheet's stage $sheet_stage"
"$mpiexec" --oversubscribe -np 2 "$fedem" "$@" -out_dir "$work/resumed" -restart "$file" -restart_allow_changes \
  > "$work/resumed.log" 2>&1 </dev/null || {
  tail -20 "$work/resumed.log"
  fail "the packing resumed from step $step at np 2 exited non-zero"
}
grep -E '^\[pack\] stage [0-9]+: .*\(resumed\)$' "$work/resumed.log" || fail "did not resume from step $step"
"$python" "$here/../checkpoint/compare_state.py" "$work/ref/packing.h5" "$work/resumed/packing.h5" ||
  fail "the resumed packing differs from the uninterrupted one"
"$python" - "$work/ref/packing.h5" <<'PY' || fail "the packing file does not carry -dem_dt's step"
import sys, h5py
dt = float(h5py.File(sys.argv[1], "r")["dem"].attrs["dt"])
print(f"packing file step {dt!r} s")
sys.exit(0 if dt == 2e-5 else 1)
PY
echo "ok: resumed from step $step at np 2, the same packing bit for bit"

#!/usr/bin/env bash
# The settlement-controlled tail interrupted and resumed gives the same rows: REF (a fixture run
# with a tail, checkpointed every -checkpoint_every steps, its log REF.log) is resumed at NP ranks
# from its second checkpoint inside the tail (the tail's rows before it, the footing's prescribed
# motion and the stage's sums of the pressure from the file); load_settlement_tail.csv, the curve
# and the summary's pressures must be REF's (same_curve.py).
# Usage: resume_tail.sh FEDEM MPIEXEC REF NP WORK PYTHON -- the run's fedem options...
set -u
here=$(cd "$(dirname "$0")" && pwd)
fedem=$1 mpiexec=$2 ref=$3 np=$4 work=$5 python=$6
shift 7
fail() {
  echo "FAIL: $*"
  exit 1
}
[ -f "$ref.log" ] || fail "no reference log $ref.log"
read -r step file < <(sed -nE 's/^\[checkpoint\] step ([0-9]+): ([^,]+), .*; stage [0-9]+ \(tail\).*$/\1 \2/p' "$ref.log" |
  awk 'NR == 2') || true
[ -n "${step:-}" ] || fail "the reference run wrote fewer than two checkpoints inside its tail"
rm -rf "$work" "$work.log"
mkdir -p "$(dirname "$work")"
"$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$work" -restart "$file" > "$work.log" 2>&1 </dev/null || {
  tail -20 "$work.log"
  fail "the run resumed from step $step at np $np exited non-zero"
}
grep "^\[checkpoint\] resuming $file at step $step " "$work.log" || fail "did not resume $file at step $step"
grep -E '^\[footing\] stage [0-9]+: tail \(resumed\)$' "$work.log" || fail "the tail was not resumed"
"$python" "$here/same_curve.py" "$ref" "$work" "tail checkpoint of step $step resumed at np $np"

#!/usr/bin/env bash
# A footing run interrupted and resumed gives the same curve: REF (a fixture run checkpointed every
# -checkpoint_every steps, its log REF.log) is resumed at NP ranks from
#   - a checkpoint inside a load increment after the first one (the curve's first rows come from
#     the checkpoint, the servo, the stage's state and the FE sheet from the file), and
#   - the checkpoint at the end of a stage (the run loop writes it one step after the stage's
#     last step: a checkpoint at that step itself would resume the ended stage),
#   - a checkpoint inside an increment after REF's first failed one, once it went back to the
#     held state (the bracket's bisection: the held state from the file's group),
# each into its own directory; the curves must be REF's (same_curve.py). The loading's last
# checkpoint before the first failure is also resumed as an earlier fedem wrote it (rows without
# the step columns).
# CASES (environment; default "mid bisection boundary old") picks which of these four are resumed.
# Usage: [CASES="..."] resume.sh FEDEM MPIEXEC REF NP WORK PYTHON -- the fixture's fedem options...
set -u
here=$(cd "$(dirname "$0")" && pwd)
fedem=$1 mpiexec=$2 ref=$3 np=$4 work=$5 python=$6
shift 7
want=" ${CASES:-mid bisection boundary old} "
wanted() { [[ "$want" == *" $1 "* ]]; }
fail() {
  echo "FAIL: $*"
  exit 1
}
[ -f "$ref.log" ] || fail "no reference log $ref.log"
# "[checkpoint] step S: FILE, ...; stage K (q = ...); module notes" -> "S FILE K"
lines=$(sed -nE 's/^\[checkpoint\] step ([0-9]+): ([^,]+), [^;]*; stage ([0-9]+) \(q = [^)]*\).*$/\1 \2 \3/p' "$ref.log")
[ -n "$lines" ] || fail "the reference run wrote no checkpoint during the loading"
# Inside the second increment or later, not at its start.
read -r mid_step mid_file _ < <(awk '$3 >= 2' <<<"$lines" | awk 'NR == 2') || true
[ -n "${mid_step:-}" ] || fail "no checkpoint inside the second increment or later"
# The first stage end with a checkpoint at its last step or the step after (the stages' lengths
# from the summary; the run starts at step 0). The run loop writes it one step after the end: a
# checkpoint at the last step itself resumed the ended stage and stepped it on (another curve).
ends=$("$python" -c "
import json, sys
s = json.load(open('$ref/summary.json'))['results']['stages']
print(' '.join(str(v['steps']) for k, v in sorted(s.items(), key=lambda kv: int(kv[0]))))")
# Every checkpoint, any stage: "S FILE"
all=$(sed -nE 's/^\[checkpoint\] step ([0-9]+): ([^,]+), .*/\1 \2/p' "$ref.log")
echo "stage lengths: $ends"
cases=""
wanted mid && cases="$mid_step $mid_file"
# The first failed row's increment is its stage (the loading's stages follow the release, stage 0).
first_failed=$(awk -F, '!/^#/ && $1 != "pressure_kPa" && $5 == 0 {print $10; exit}' "$ref/load_settlement.csv")
if [ -n "$first_failed" ]; then
  read -r bis_step bis_file _ < <(awk -v f="$first_failed" '$3 > f' <<<"$lines" | awk 'NR == 2') || true
  [ -n "${bis_step:-}" ] || fail "no checkpoint inside an increment after the first failed one (stage $first_failed)"
  wanted bisection && cases="$cases
$bis_step $bis_file"
fi
at=0
boundary=""
for n in $ends; do
  at=$((at + n))
  # The stage's last step (a checkpoint there would be the bug) or the step after it.
  f=$(awk -v a=$at '$1 == a || $1 == a + 1 {print $1, $2; exit}' <<<"$all")
  if [ -n "$f" ]; then
    boundary=$f
    break
  fi
done
[ -n "$boundary" ] || fail "no checkpoint at or right after a stage's end: change -checkpoint_every"
wanted boundary && cases="$cases
$boundary"
echo "resuming from:"
echo "$cases"
mkdir -p "$work"
status=0
while read -r step file; do
  [ -n "$step" ] || continue
  out=$work/from_$step
  rm -rf "$out"
  "$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$out" -restart "$file" > "$out.log" 2>&1 </dev/null || {
    tail -20 "$out.log"
    fail "the run resumed from step $step at np $np exited non-zero"
  }
  grep "^\[checkpoint\] resuming $file at step $step " "$out.log" || fail "did not resume $file at step $step"
  grep -E '^\[footing\] stage [0-9]+: .*\(resumed\)$' "$out.log"
  "$python" "$here/same_curve.py" "$ref" "$out" "checkpoint of step $step resumed at np $np" || status=1
done <<<"$cases"
# The last checkpoint of the loading before its first failure (two rows or more recorded)
# rewritten as an earlier fedem wrote its curve, without the step columns (old_curve_checkpoint.py):
# the restored rows' steps are rebuilt from the stage in progress, and the curve, step columns
# included, is REF's.
wanted old || exit $status
read -r old_step old_file _ < <(awk -v f="${first_failed:-1000000}" '$3 >= 3 && $3 <= f' <<<"$lines" | tail -1) || true
[ -n "${old_step:-}" ] || fail "no checkpoint inside the third increment or later, before the first failure"
out=$work/old_curve
rm -rf "$out"
"$python" "$here/old_curve_checkpoint.py" "$old_file" "$work/old_curve.h5" || fail "could not rewrite $old_file"
"$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$out" -restart "$work/old_curve.h5" > "$out.log" 2>&1 </dev/null || {
  tail -20 "$out.log"
  fail "the run resumed from the rewritten checkpoint of step $old_step exited non-zero"
}
grep "^\[checkpoint\] resuming $work/old_curve.h5 at step $old_step " "$out.log" || fail "did not resume at step $old_step"
"$python" "$here/same_curve.py" "$ref" "$out" "step $old_step without the step column, resumed at np $np" \
  mechanism_unbalanced_ratio,sheet_speed_m_s,window_pressure_kPa,rejected_holds || status=1
exit $status

#!/usr/bin/env bash
# SIGTERM to one rank of a running np = 2 run: every rank stops after the same step, writes a
# checkpoint, prints the command that resumes, and exits non-zero; that very command then ends
# the run bitwise where the uninterrupted run ends.
# Usage: sigterm.sh FEDEM MPIEXEC WORK PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 python=$4
shift 5
dir=$work/sigterm
rm -rf "$dir"
mkdir -p "$dir"
"$mpiexec" --oversubscribe -np 2 "$fedem" "$@" -out_dir "$dir/run" -dem_export_file "$dir/run.txt" \
  > "$dir/stopped.log" 2>&1 &
launcher=$!
for _ in $(seq 1 600); do
  grep -q '^\[dem\] [0-9]* particles' "$dir/stopped.log" && break
  sleep 0.05
done
grep -q '^\[dem\] [0-9]* particles' "$dir/stopped.log" || { kill "$launcher"; fail "the run did not start"; }
rank=$(pgrep -P "$launcher" | tail -1)  # one rank only: the others must learn it from the flag
[ -n "$rank" ] || fail "no rank process under the launcher"
kill -TERM "$rank"
rc=0
wait "$launcher" || rc=$?
grep -v '^\[dem\] step' "$dir/stopped.log" | head -8 || true
[ $rc -ne 0 ] || fail "exit code 0 after SIGTERM"
step=$(sed -nE 's/^\[checkpoint\] SIGTERM: stopped after step ([0-9]+) of 2000 .*/\1/p' "$dir/stopped.log")
[ -n "$step" ] && [ "$step" -gt 0 ] && [ "$step" -lt 2000 ] || fail "no stop line with a step inside the run"
[ -f "$dir/run/checkpoints/$(printf 'ckpt_%09d.h5' "$step")" ] || fail "no checkpoint of step $step"
grep -q "fedem: stopped by SIGTERM after step $step" "$dir/stopped.log" || fail "no error line"
cmd=$(sed -n 's/^\[checkpoint\] resume with: //p' "$dir/stopped.log")
echo "ok: stopped after step $step; resuming with: $cmd"
eval "$cmd" > "$dir/resumed.log" 2>&1 || { cat "$dir/resumed.log"; fail "the resume command failed"; }
same_export "$work/np2/full.txt" "$dir/run.txt" "stopped by SIGTERM at step $step and resumed"

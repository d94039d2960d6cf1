#!/usr/bin/env bash
# The uninterrupted 2,000-step run at NP, checkpointed every 100 steps, and the two checkpoints the
# restart tests resume from: one whose neighbour lists need no rebuild (the first at or after
# step 1,000) and one taken at a step after which a rebuild was pending (the step before that
# checkpoint's last rebuild, made by a short restarted run ending there). Also checks that
# writing checkpoints leaves the run bitwise unchanged (at np = 1; checkpoint_dem_restore checks
# it in-process at every rank count).
# Usage: reference.sh FEDEM MPIEXEC WORK NP PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 np=$4 python=$5
shift 6
dir=$work/np$np
rm -rf "$dir"
mkdir -p "$dir"
run "$np" full "$@" -checkpoint_every 100
if [ "$np" = 1 ]; then
  run "$np" plain "$@"
  same_export "$dir/plain.txt" "$dir/full.txt" "np=$np, checkpointed every 100 steps against no checkpoints"
fi
read -r f_step f_file lists _ < <(checkpoint_lines "$dir/full.log" | awk '$1 >= 1000 && $4 == "no"' | head -1) || true
[ -n "${f_step:-}" ] || fail "no checkpoint at or after step 1000 without a pending rebuild"
echo "ok: step $f_step: lists of step $lists, no rebuild pending"
# After step $lists a rebuild was pending (it ran at the start of the next step).
from=$(( lists / 100 * 100 ))
t_step=$lists
if [ "$from" -eq "$t_step" ]; then
  t_file=$dir/full/checkpoints/$(printf 'ckpt_%09d.h5' "$t_step")
  line=$(checkpoint_lines "$dir/full.log" | awk -v s="$t_step" '$1 == s')
else
  run "$np" pending "$@" -dem_steps "$t_step" -checkpoint_every 1000000 \
    -restart "$dir/full/checkpoints/$(printf 'ckpt_%09d.h5' "$from")"
  t_file=$dir/pending/checkpoints/$(printf 'ckpt_%09d.h5' "$t_step")
  line=$(checkpoint_lines "$dir/pending.log" | awk -v s="$t_step" '$1 == s')
fi
[ "$(echo "$line" | awk '{print $4}')" = yes ] || fail "the checkpoint at step $t_step has no pending rebuild: $line"
echo "ok: step $t_step: a rebuild pending ($t_file)"
printf '%s %s\n%s %s\n' "$f_step" "$f_file" "$t_step" "$t_file" > "$dir/cases"

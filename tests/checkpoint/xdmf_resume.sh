#!/usr/bin/env bash
# A run resumed into its own output directory keeps the interrupted run's snapshots in its XDMF
# series: 300 steps with a snapshot every 50, interrupted after step 200 (its run ended there),
# resumed at np = 1 from the checkpoint at step 100 to step 300. Each series named (particles,
# and geogrid for a coupled deck) must list the snapshots of steps 50 to 300 once each, in order,
# and each file it names must exist.
# Usage: xdmf_resume.sh FEDEM MPIEXEC WORK NAME "SERIES..." -- deck options...
set -u
fedem=$1 mpiexec=$2 work=$3 name=$4 series=$5
shift 6
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
dir=$work/xdmf_resume_$name
rm -rf "$dir"
mkdir -p "$dir"
"$mpiexec" --oversubscribe -np 2 "$fedem" "$@" -dem_steps 200 -dem_output_every 50 -checkpoint_every 100 \
  -out_dir "$dir/run" > "$dir/first.log" 2>&1 || { cat "$dir/first.log"; fail "first run"; }
"$mpiexec" --oversubscribe -np 1 "$fedem" "$@" -dem_steps 300 -dem_output_every 50 \
  -restart "$dir/run/checkpoints/ckpt_000000100.h5" -out_dir "$dir/run" > "$dir/resumed.log" 2>&1 ||
  { cat "$dir/resumed.log"; fail "resumed run"; }
expected="000000050 000000100 000000150 000000200 000000250 000000300 "
for s in $series; do
  listed=$(grep -o "Grid Name=\"${s}_[0-9]*.h5\"" "$dir/run/$s.xdmf" | grep -o '[0-9]\{9\}' | tr '\n' ' ')
  [ "$listed" = "$expected" ] || fail "$s.xdmf lists '$listed', expected '$expected'"
  for k in $listed; do [ -f "$dir/run/${s}_$k.h5" ] || fail "${s}_$k.h5 is listed but missing"; done
done
echo "OK: the resumed run's XDMF series ($series) hold the snapshots of steps 50 to 300"

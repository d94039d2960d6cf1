#!/usr/bin/env bash
# Checkpoint benchmark (not a test): size per particle, write seconds and read seconds of a
# checkpoint of a settled bed (all 245k particles of the benchmark packing by default), at each rank count,
# against the cost of 100 DE steps of the same packing (the write must cost less).
#   - write: 200 steps of inputs/bench.opts with -checkpoint_every 100 (two checkpoints; the
#     stepping seconds exclude them), so the particles carry contacts and histories;
#   - read: -restart of the step-100 checkpoint at every rank count (open, checks, read, send to
#     the owners, rebuild the lists), from the "read and restored" line.
# Usage: tools/bench_checkpoint.sh [BED] [N=0: all] [NP list="1 2"]
#   BED: the packing (tools/bench_bed.sh says what and the default). FEDEM (default: build/src/fedem)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/tools/bench_bed.sh"
bed=""
if [ $# -gt 0 ] && ! [[ $1 =~ ^[0-9]+$ ]]; then
  bed=$1
  shift
fi
packing=$(bench_bed bench_checkpoint.sh "$bed")
n=${1:-0}
nps=${2:-"1 2"}
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
[ -x "$fedem" ] || { echo "bench_checkpoint.sh: no fedem at $fedem (run tools/setup.sh)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=$here/out/bench_checkpoint
rm -rf "$out"
mkdir -p "$out"
(zcat -f "$packing" 2>/dev/null || true) | awk -v n="$n" '/^#/ {next} {print; if (++k == n) exit}' > "$work/bed.txt"
deck=("$here/inputs/bench.opts" -dem_particles_file "$work/bed.txt")
field() {  # field FILE KEY...: a number from summary.json
  python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2:]:
    d = d[k]
print(d)" "$@"
}
printf "%-4s %10s %10s %12s %14s %12s   %s\n" np particles "MB/ckpt" "B/particle" "write s/ckpt" "100 steps s" "read s at np = ..."
for np in $nps; do
  dir=$out/np$np
  mpirun --oversubscribe -np "$np" "$fedem" "${deck[@]}" -dem_steps 200 -checkpoint_every 100 -out_dir "$dir" \
    > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  s=$dir/summary.json
  particles=$(field "$s" results particles)
  bytes=$(field "$s" results checkpoint_bytes)
  write=$(field "$s" results checkpoint_seconds)
  stepping=$(field "$s" wall_seconds stepping)
  reads=""
  for rnp in $nps; do
    rdir=$out/np${np}_read_np$rnp
    mpirun --oversubscribe -np "$rnp" "$fedem" "${deck[@]}" -dem_steps 100 -out_dir "$rdir" \
      -restart "$dir/checkpoints/ckpt_000000100.h5" > "$rdir.log" 2>&1 || { cat "$rdir.log"; exit 1; }
    reads+="$rnp: $(sed -nE 's/.*read and restored in ([0-9.]+) s/\1/p' "$rdir.log")  "
  done
  python3 -c "
import sys
n, b, w, st = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
print('%-4s %10d %10.1f %12.0f %14.3f %12.3f   %s' % (sys.argv[5], n, b / 2 / 1e6, b / 2 / n, w / 2, st / 2, sys.argv[6]))
" "$particles" "$bytes" "$write" "$stepping" "$np" "$reads"
done
find "$out" -name '*.h5' -delete  # about 0.7 GB of checkpoints and snapshots: keep the numbers only
echo "Logs and summaries: $out"

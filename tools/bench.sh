#!/usr/bin/env bash
# DEM benchmark: fedem (and LIGGGHTS 3.8 beside it, when `liggghts` is installed) on the first N
# particles of a settled bed, 2,000 steps, at each rank count; prints particle-steps per second of
# the stepping loop, contacts per particle, memory per particle, fedem's per-phase split, the
# fedem/LIGGGHTS ratio measured side by side, and fedem's scaling within each repeat.
# Usage: tools/bench.sh [BED] [N=80000] [NP list="1 2"] [repeats=1]
#   BED: a particle file sorted by height ("x y z r" per line, may be .gz), so that its first N
#        lines are a settled bed; by default $FEDEM_BENCH_DIR/packing_245k.txt.gz, or the
#        project's shared packing when it is present beside the repository.
#   FEDEM (default: build/src/fedem). The peer's input is tools/peer/bench.liggghts.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/tools/bench_bed.sh"
bed=""
if [ $# -gt 0 ] && ! [[ $1 =~ ^[0-9]+$ ]]; then
  bed=$1
  shift
fi
bed=$(bench_bed bench.sh "$bed")
n=${1:-80000}
nps=${2:-"1 2"}
repeats=${3:-1}
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
[ -x "$fedem" ] || { echo "bench.sh: no fedem at $fedem (run tools/setup.sh)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=$here/out/bench
mkdir -p "$out"
# The first N particles (the file is sorted by height: a settled bed).
(zcat -f "$bed" 2>/dev/null || true) | awk -v n="$n" '/^#/ {next} {print; if (++k == n) exit}' > "$work/bed.txt"
[ "$(wc -l < "$work/bed.txt")" -eq "$n" ] || { echo "bench.sh: the packing has fewer than $n particles" >&2; exit 1; }
have_lig=0
if command -v liggghts >/dev/null 2>&1; then
  have_lig=1
  python3 "$here/tools/peer/bed_to_data.py" "$bed" "$n" "$work/bench.data"
  cp "$here/tools/peer/bench.liggghts" "$work/"
else
  echo "bench.sh: liggghts is not installed (apt-get install liggghts): fedem runs alone, no ratio"
fi
printf "%-4s %-3s %14s %10s %16s %16s %10s\n" np rep "fedem Mpst/s" "contacts/p" "tracked B/p" "resident B/p" "LIGGGHTS"
# Each repeat runs every rank count back to back, so that the scaling compares runs made under
# the same load of a shared host.
declare -A psps_of
for rep in $(seq "$repeats"); do
  for np in $nps; do
    dir=$out/n${n}_np${np}_rep${rep}
    mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/bench.opts" -dem_particles_file "$work/bed.txt" \
      -out_dir "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
    read -r psps cpp mem res < <(python3 -c "
import json, sys
r = json.load(open('$dir/summary.json'))['results']
print(r['particle_steps_per_second'], r['contacts_per_particle'], r['memory_tracked_bytes_per_particle'],
      r['memory_resident_growth_bytes_per_particle'])")
    lig="-"
    if [ $have_lig -eq 1 ]; then
      (cd "$work" && mpirun --oversubscribe -np "$np" liggghts -in bench.liggghts -var datafile bench.data \
        -var nsteps 2000 > "$dir.liggghts.log" 2>&1)
      loop=$(grep "Loop time of .* for 2000 steps" "$dir.liggghts.log" | awk '{print $4}')
      lig=$(python3 -c "print('%.2f M/s (fedem %.2fx)' % ($n * 2000 / $loop / 1e6, $psps / ($n * 2000 / $loop)))")
    fi
    printf "%-4s %-3s %14.2f %10.2f %16.0f %16.0f %s\n" "$np" "$rep" "$(python3 -c "print($psps/1e6)")" "$cpp" "$mem" "$res" "$lig"
    psps_of[$np]=$psps
  done
  first=${nps%% *}
  for np in $nps; do
    [ "$np" = "$first" ] && continue
    python3 -c "print('     repeat $rep: fedem np=$np / np=$first = %.2f' % (${psps_of[$np]} / ${psps_of[$first]}))"
  done
done
echo
echo "fedem per-phase split (seconds, max over ranks), last repeat:"
for np in $nps; do
  python3 -c "
import json
d = json.load(open('$out/n${n}_np${np}_rep${repeats}/summary.json'))
print('  np=$np', ', '.join('%s %.2f' % (k.replace('DEM ', ''), v) for k, v in d['stepping_split_seconds'].items()))"
done
echo "Summaries and logs: $out"

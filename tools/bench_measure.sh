#!/usr/bin/env bash
# Cost of each measurement (-measure_* options) on a full-scale packing, next to the cost of a DE
# step: fedem's plain DEM study runs STEPS steps on the packing and takes every measurement at the
# end ('final'; the porosity change and displacement from 'initial'), with the footing study's
# boxes (stress 0.05 x 0.3 x 0.025 m over the whole 1.1 x 0.3 x 0.9 m box and the column under
# x = 0.55 m; porosity 0.1 x 0.3 x 0.1 m). Prints seconds per measurement (the maximum over ranks)
# and their equivalent in DE steps. Timings are wall clock: noisy on a shared machine, so repeat.
# Usage: tools/bench_measure.sh [PACKING] [NP=2] [STEPS=20]
#   PACKING: 'x y z r' lines, plain or .gz (default: $FEDEM_BENCH_DIR/packing_245k.txt.gz; see
#   tools/bench_bed.sh); FEDEM: build/src/fedem.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=tools/bench_bed.sh
. "$here/tools/bench_bed.sh"
packing=$(bench_bed "$0" "${1:-}")
np=${2:-2}
steps=${3:-20}
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
[ -x "$fedem" ] || { echo "bench_measure.sh: no fedem at $fedem (build first)" >&2; exit 1; }
[ -f "$packing" ] || { echo "bench_measure.sh: no packing at $packing (give it as the first argument)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case "$packing" in
  *.gz) zcat "$packing" > "$work/packing.txt" ;;
  *) cp "$packing" "$work/packing.txt" ;;
esac
mpirun --oversubscribe -np "$np" "$fedem" -study dem -dem_particles_file "$work/packing.txt" -dem_steps "$steps" \
  -measure_fabric_at final -measure_stress_at final -measure_stress_box 0.05,0.3,0.025 \
  -measure_stress_profile 0.55,0.15 -measure_porosity_at final -measure_porosity_box 0.1,0.3,0.1 \
  -measure_porosity_change initial,final -measure_displacement initial,final -measure_network_at final \
  -out_dir "$work/out" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
grep "^\[measure\]" "$work/run.log"
"$python" - "$work/out/summary.json" "$np" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r, ph = s["results"], s["wall_seconds"]
step = ph["stepping"] / r["steps_run"]
print(f"{r['particles']} particles, {r['contacts']} contacts, np {sys.argv[2]}: one DE step {step * 1e3:.1f} ms "
      f"(mean of {r['steps_run']}); particle snapshot {ph['output'] * 1e3:.0f} ms")
print(f"{'measurement':<16} {'seconds':>9} {'DE steps':>9}")
names = ["contacts", "fabric", "stress", "stress_profile", "porosity", "displacement", "network"]
total = 0.0
for n in names:
    t = ph.get("measure_" + n)
    if t is None:
        continue
    total += t
    print(f"{n:<16} {t:9.3f} {t / step:9.1f}")
print(f"{'all':<16} {total:9.3f} {total / step:9.1f}")
print("('contacts' gathers the contacts with their geometry once for fabric, stress and network;"
      " porosity is timed at both stages, displacement and network include writing their HDF5 files)")
PY

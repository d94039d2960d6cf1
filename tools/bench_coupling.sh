#!/usr/bin/env bash
# Coupling benchmark: the paper's geogrid (Tensar SS-0, 760 x 300 mm, 4/1/1 bricks per rib
# segment, ~1,950 bricks, ~30,000 interface triangles) inside a footing-sized bed (the
# benchmark's 245k-particle packing, 1.1 x 0.3 m box). The particles within a rib thickness of the
# grid plane are removed, the grid is clamped at its two end ribs and the bed runs 1,000 DE steps
# with an FE step every 10. Prints, per rank count, the cost per DE step of the particle-particle
# contacts and of the particle-facet contacts (detection + contact law + Eq. 12 transfer), the
# exchange (facet distribution, PetscSF reductions and broadcasts) and the FE step.
# Usage: tools/bench_coupling.sh [BED] [NP list="1 2"] [grid height z (m)=0.45]
#   BED: the packing (tools/bench_bed.sh says what and the default). FEDEM (default: build/src/fedem)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/tools/bench_bed.sh"
bed=""
if [ $# -gt 0 ] && [ -f "$1" ]; then
  bed=$1
  shift
fi
packing=$(bench_bed bench_coupling.sh "$bed")
nps=${1:-"1 2"}
zg=${2:-0.45}
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
[ -x "$fedem" ] || { echo "bench_coupling.sh: no fedem at $fedem (run tools/setup.sh)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=$here/out/bench_coupling
mkdir -p "$out"
# Drop the particles that would cut through the sheet (rib thickness 1.3 mm, 0.5 mm of clearance).
zcat -f "$packing" | awk -v zg="$zg" '/^#/ {next} {d = $3 - zg; if (d < 0) d = -d; if (d >= $4 + 0.00115) print}' \
  > "$work/bed.txt"
n=$(wc -l < "$work/bed.txt")
echo "$n particles, geogrid mid-plane at z = $zg m"
printf "%-4s %12s %12s %12s %12s %12s %10s %10s\n" np "p-p us/st" "p-facet us/st" "exchange" "FE step" \
  "total us/st" "facet/p-p" "fcontacts"
for np in $nps; do
  dir=$out/np${np}
  mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/bench.opts" -study heap -dem_particles_file "$work/bed.txt" \
    -dem_steps 1000 -out_dir "$dir" -fe_grid_layers 1 -fe_grid_top_z "$zg" -fe_interval 10 \
    -fe_mass_scaling auto -fe_damping_mode fixed -fe_damping_coefficient 0 -fe_output 0 -heap_clamp_length 1.5e-3 \
    > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  python3 - "$dir/summary.json" "$np" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s, r = d["stepping_split_seconds"], d["results"]
steps = r["steps"]
us = lambda k: 1e6 * s.get(k, 0.0) / steps
facet = us("IFACE contacts")
pp = us("DEM forces") - facet  # the facet contacts run inside the DEM force phase
total = 1e6 * d["wall_seconds"]["stepping"] / steps
print("%-4s %12.1f %12.1f %12.1f %12.1f %12.1f %10.3f %10d" % (sys.argv[2], pp, facet, us("IFACE exchange"),
      us("FE step"), total, facet / pp, r["facet_contacts"]))
PY
done
echo "Summaries and logs: $out"

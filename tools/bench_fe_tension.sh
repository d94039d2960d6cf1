#!/usr/bin/env bash
# Refinement table of the SS-0 sheet in uniaxial tension (inputs/geogrid-tension.opts, study
# geogrid_tension) for both bricks: hex8 (the paper's, fully integrated) and hex8_im (incompatible
# modes). Each mesh (bricks per rib segment / across a rib / through the thickness) is solved by the
# direct sparse solve (the same linear problem dynamic relaxation converges to); the table gives
# the grip-to-grip and the rib-gauge secant stiffness per metre width against E A_rib / pitch
# (183.84 kN/m for the 760 x 300 mm sheet: pitch (300 - 3)/10 = 29.7 mm), then the deck's own
# relaxation at the paper's 4/1/1 mesh for both bricks (steps, dt, Lanczos iterations).
# Usage: tools/bench_fe_tension.sh [NP] [MESH ...]     (MESH as 4/1/1; FEDEM=/path/to/fedem)
# Defaults: NP 2; meshes 4/1/1 8/2/1 16/4/1 32/2/1 32/8/1 64/8/1 (64/8/1: 234,944 bricks, several
# GB for the factorisation).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
np=${1:-2}
shift || true
meshes=${*:-4/1/1 8/2/1 16/4/1 32/2/1 32/8/1 64/8/1}
out=${FEDEM_BENCH_DIR:-$(mktemp -d)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() {  # dir, element, seg, width, thick, extra options...
  local dir=$1 el=$2 s=$3 w=$4 t=$5
  shift 5
  mkdir -p "$dir"
  mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/geogrid-tension.opts" -out_dir "$dir" -fe_output 0 \
    -fe_element "$el" -fe_grid_segment_elements "$s" -fe_grid_width_elements "$w" \
    -fe_grid_thickness_elements "$t" "$@" > "$dir/log.txt" 2>&1 || { tail -3 "$dir/log.txt"; exit 1; }
}
row() {  # summary.json, label
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); r = d["results"]
print(f"{sys.argv[2]:<9} {r['element']:<8} {r['elements']:>8,d} {r['secant_stiffness_kN_per_m']:9.2f} "
      f"{100 * r['stiffness_error']:+8.2f} % {r['rib_secant_stiffness_kN_per_m']:9.2f} "
      f"{100 * r['rib_stiffness_error']:+8.2f} % {r['expected_stiffness_kN_per_m']:8.2f}")
PY
}
echo "Direct solve, np = $np (bricks per segment/width/thickness; stiffness per metre width, kN/m):"
printf "%-9s %-8s %8s %9s %10s %9s %10s %8s\n" mesh element bricks grip "error" rib "error" "E A/p"
for m in $meshes; do
  IFS=/ read -r s w t <<< "$m"
  for el in hex8 hex8_im; do
    d=$out/direct_${el}_${s}_${w}_${t}
    run "$d" "$el" "$s" "$w" "$t" -tension_solver direct
    row "$d/summary.json" "$m"
  done
done
echo
echo "The deck's dynamic relaxation at the paper's 4/1/1 mesh, np = $np:"
printf "%-8s %7s %11s %11s %9s %9s %10s\n" element steps "grip kN/m" "rib kN/m" "dt (s)" "Lanczos" "wall (s)"
for el in hex8 hex8_im; do
  d=$out/relax_$el
  run "$d" "$el" 4 1 1
  python3 - "$d/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); r = d["results"]
wall = d["wall_seconds"]["relaxation"]
print(f"{r['element']:<8} {r['steps']:7d} {r['secant_stiffness_kN_per_m']:11.2f} {r['rib_secant_stiffness_kN_per_m']:11.2f} "
      f"{r['dt']:9.3e} {r['lanczos_iterations']:6d} its {wall:10.2f}")
PY
done

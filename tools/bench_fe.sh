#!/usr/bin/env bash
# FE step cost of the geogrid: microseconds per element per FE step for the paper's SS-0 sheet
# (1,951 bricks, 4 per rib segment) and a ~10x finer one (19,151 bricks, 44 per segment), at
# np = 1 and 2. Each run is a fixed number of dynamic-relaxation steps of the geogrid_tension
# study; the cost comes from its summary.json: the PETSc-event timers "FE internal force" + "FE
# update" (per rank, max over ranks) divided by elements x steps, and the whole relaxation loop
# (with residual checks every 10 steps) the same way. The deck's own mesh (32 per segment, 2 across
# a rib) is overridden: 1 brick across a rib and through the thickness, as the paper.
# Both bricks: hex8 (the paper's) and hex8_im (incompatible modes, condensed per element and
# applied as K_c u: 4.6 KB of K_c and 720 B of mode data per element on top of the 1.6 KB
# geometry); ELEMENTS="hex8" to time one.
# Usage: tools/bench_fe.sh [steps]     (FEDEM=/path/to/fedem to choose the binary)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fedem=${FEDEM:-$(command -v fedem || echo "$here/build/src/fedem")}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
steps=${1:-2000}
out=${FEDEM_BENCH_DIR:-$(mktemp -d)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
printf "%-8s %-8s %8s %3s %7s %22s %22s\n" mesh element elements np steps "us/elem/step kernels" "us/elem/step loop"
for el in ${ELEMENTS:-hex8 hex8_im}; do
for seg in 4 44; do
  for np in 1 2; do
    dir="$out/${el}_seg${seg}_np${np}"
    mkdir -p "$dir"
    mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/geogrid-tension.opts" -out_dir "$dir" -fe_element "$el" \
      -fe_grid_segment_elements "$seg" -fe_grid_width_elements 1 -fe_grid_thickness_elements 1 -fe_tolerance 1e-300 -fe_max_steps "$steps" -tension_allow_unconverged \
      -fe_output 0 > "$dir/log.txt" 2>&1
    python3 - "$dir/summary.json" "$seg" "$np" "$el" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
name = "paper" if sys.argv[2] == "4" else "10x"
print(f"{name:<8} {sys.argv[4]:<8} {r['elements']:8d} {sys.argv[3]:>3} {r['steps']:7d} {r['us_per_element_step_kernels']:22.4f} "
      f"{r['us_per_element_step']:22.4f}")
PY
  done
done
done

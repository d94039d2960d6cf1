#!/usr/bin/env bash
# The force-network picture in docs/images: the bed tests/data/bed_4k.txt (the lowest 4,000
# particles of the full-scale packing, in a 0.15 x 0.3 m box) settled under gravity for 40,000 steps
# (0.3 s; unbalanced-force ratio about 0.006; about 30 s at np 2), its contact network at the end
# drawn by ParaView (tools/network_screenshot.py), then reduced to a 256-colour PNG.
# Usage: tools/make_network_picture.sh [PNG=docs/images/force_network_bed_4k.png] [NP=2]
#   FEDEM (default: build/src/fedem); needs Debian's paraview, python3-paraview and xvfb.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
png=${1:-$here/docs/images/force_network_bed_4k.png}
np=${2:-2}
fedem=${FEDEM:-$here/build/src/fedem}
command -v pvpython >/dev/null && command -v xvfb-run >/dev/null ||
  { echo "make_network_picture.sh: needs pvpython and xvfb-run (apt-get install paraview python3-paraview xvfb)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mpirun --oversubscribe -np "$np" "$fedem" -study dem -dem_particles_file "$here/tests/data/bed_4k.txt" \
  -dem_box 0,0.15,0,0.3,0,0.3 -dem_steps 40000 -measure_network_at final -out_dir "$out" > "$out/run.log" ||
  { cat "$out/run.log"; exit 1; }
grep "^\[dem\] done" "$out/run.log"
xvfb-run -a pvpython "$here/tools/network_screenshot.py" "$out/network_final.xdmf" "$out/network.png" --width 1400
/usr/bin/python3 - "$out/network.png" "$png" <<'PY' || cp "$out/network.png" "$png"
import sys
from PIL import Image
Image.open(sys.argv[1]).convert("RGB").quantize(256).save(sys.argv[2], optimize=True)
PY
echo "$png"

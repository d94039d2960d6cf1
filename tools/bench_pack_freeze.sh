#!/usr/bin/env bash
# Does freezing the lower layers (-pack_freeze_depth) change the sample? Packs one small sample
# twice, with the deck's freezing and without (-pack_freeze_depth 0), from the same clouds, and
# prints the interior porosity and fabric diagonals of both and their differences (the claim:
# below 0.005). The sample is 0.1 x 0.1 m, 0.2 m deep in four 0.05 m layers (about 1,900
# particles), so layers 3 and 4 settle over frozen ones with the 0.1 m default depth.
# Usage: tools/bench_pack_freeze.sh [NP=2] [fedem options...]   (a few minutes per run at np 2)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
np=${1:-2}
shift || true
fedem=${FEDEM:-$here/build/src/fedem}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$here/out/bench-pack-freeze
mkdir -p "$out"
for depth in 0.1 0; do
  nice mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/pack-demo.opts" -out_dir "$out/freeze_$depth" \
    -dem_box 0,0.1,0,0.1,0,0.4 -pack_top_z 0.2 -pack_freeze_depth "$depth" "$@" > "$out/freeze_$depth.log" 2>&1 ||
    { tail -5 "$out/freeze_$depth.log"; exit 1; }
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
r = {d: json.load(open(f"{out}/freeze_{d}/summary.json"))["results"] for d in ("0.1", "0")}
w = {d: json.load(open(f"{out}/freeze_{d}/summary.json"))["wall_seconds"] for d in ("0.1", "0")}
def row(name, f):
    a, b = f(r["0.1"]), f(r["0"])
    print(f"{name:22s} {a:9.4f} {b:9.4f} {a - b:+9.4f}  {'ok' if abs(a - b) < 0.005 else 'ABOVE 0.005'}")
print(f"{'':22s} {'frozen':>9s} {'free':>9s} {'diff':>9s}")
row("porosity (interior)", lambda s: s["porosity_interior"])
row("porosity (whole)", lambda s: s["porosity"])
for k, n in ((0, "xx"), (4, "yy"), (8, "zz")):
    row(f"fabric {n}", lambda s, k=k: s["fabric"][k])
print(f"particles {r['0.1']['pack_particles']} / {r['0']['pack_particles']}, steps {r['0.1']['steps']} / {r['0']['steps']}, wall {w['0.1']} / {w['0']}")
PY

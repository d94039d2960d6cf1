#!/usr/bin/env bash
# Do the packing's two shortcuts change the sample? Packs one small sample four times from the
# same seed: the reference (no freezing, every layer settled to -pack_tolerance), with the lower
# layers frozen (-pack_freeze_depth $FREEZE, default 0.1 as the full-scale deck), with the layers settled only to -pack_layer_tolerance
# 0.1 before the next cloud (the layer a trim cuts, the trims and the final settling stay at
# -pack_tolerance 0.05), and with
# both (the full-scale deck's setting); and the reference once more from another seed, for the
# sampling spread a difference has to be read against. It prints the interior and whole porosity,
# the fabric diagonals and the coordination number of each and their differences from the
# reference (the claim: porosity and fabric within 0.005). The sample is 0.15 x 0.15 m, 0.2 m
# deep in four 0.05 m layers (about 4,300 particles), so layers 3 and 4 settle over frozen ones.
# Usage: tools/bench_pack_shortcuts.sh [NP=2] [fedem options...]   (about a minute per packing at np 2, five packings)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
np=${1:-2}
shift || true
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$here/out/bench-pack-shortcuts
mkdir -p "$out"
freeze=${FREEZE:-0.1}
declare -A opts=([reference]="-pack_freeze_depth 0" [frozen]="-pack_freeze_depth $freeze"
                 [layer_tol]="-pack_freeze_depth 0 -pack_layer_tolerance 0.1"
                 [both]="-pack_freeze_depth $freeze -pack_layer_tolerance 0.1"
                 [seed_2]="-pack_freeze_depth 0 -pack_seed 2")
for run in reference frozen layer_tol both seed_2; do
  # shellcheck disable=SC2086
  nice mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/pack-demo.opts" -out_dir "$out/$run" \
    -dem_box 0,0.15,0,0.15,0,0.4 -pack_top_z 0.2 ${opts[$run]} "$@" > "$out/$run.log" 2>&1 ||
    { tail -5 "$out/$run.log"; exit 1; }
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
runs = ("reference", "frozen", "layer_tol", "both", "seed_2")
s = {k: json.load(open(f"{out}/{k}/summary.json")) for k in runs}
r = {k: v["results"] for k, v in s.items()}
bad = False
def row(name, f, claim=True):
    global bad
    ref = f(r["reference"])
    cells = [f"{ref:9.4f}"]
    for k in runs[1:]:
        d = f(r[k]) - ref
        over = claim and k != "seed_2" and abs(d) >= 0.005
        bad |= over
        cells.append(f"{f(r[k]):9.4f} {d:+8.4f}{'!' if over else ' '}")
    print(f"{name:20s} " + "  ".join(cells))
print(f"{'':20s} {'reference':>9s}  " + "  ".join(f"{k:>18s}" for k in runs[1:]))
row("porosity (interior)", lambda x: x["porosity_interior"])
row("porosity (whole)", lambda x: x["porosity"])
for k, n in ((0, "xx"), (4, "yy"), (8, "zz")):
    row(f"fabric {n}", lambda x, k=k: x["fabric"][k])
row("coordination", lambda x: x["coordination_number"], claim=False)
print("particles " + " / ".join(str(r[k]["pack_particles"]) for k in runs))
print("steps     " + " / ".join(str(r[k]["steps"]) for k in runs))
print("wall s    " + " / ".join(f"{s[k]['wall_seconds']['total']:.0f}" for k in runs))
print("shortcuts all within 0.005 of the reference" if not bad else "SOME ABOVE 0.005 (marked !)")
sys.exit(1 if bad else 0)
PY

#!/usr/bin/env bash
# Packing benchmark: times the demo packing (inputs/pack-demo.opts: about 7,500 particles in five
# layers) and prints particles, layers, steps, wall time, particle-steps per second (each layer's
# steps times the particles in the sample while it settles) and the porosity it reached.
# With FULL=1 it also times the first layer of the full-scale sample (inputs/pack-footing.opts)
# for FULL_STEPS steps (default 5,000; the run then stops at its step cap, which is expected) and
# estimates the whole sample from that rate.
# Usage: [FULL=1] [FULL_STEPS=5000] tools/bench_pack.sh [NP=2] [fedem options...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
np=${1:-2}
shift || true
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
[ -x "$fedem" ] || { echo "bench_pack.sh: no fedem at $fedem (run tools/setup.sh)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$here/out/bench-pack
mkdir -p "$out"
start=$(date +%s.%N)
mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/pack-demo.opts" -out_dir "$out/demo" "$@" \
  -progress_seconds 1 > "$out/demo.log" 2>&1 || { tail -5 "$out/demo.log"; exit 1; }
end=$(date +%s.%N)
python3 - "$out/demo" "$out/demo.log" "$(echo "$end - $start" | bc)" "$np" <<'PY'
import json, re, sys
run, log, wall, np = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
r = json.load(open(f"{run}/summary.json"))["results"]
# Particles present during each stage: the layers' clouds added, the trims' removals taken off.
new, removed = {}, {}
for line in open(log):
    m = re.match(r"\[pack\] step \d+  (.*?) \(\+\d+\)  .*? (\d+) new particles", line)
    if m: new[m.group(1)] = int(m.group(2))
    m = re.match(r"\[pack\] step \d+  (.*?) \(\+\d+\)  .*? (\d+) particles removed", line)
    if m: removed[m.group(1)] = int(m.group(2))
n, psteps, secs, layers = 0, 0.0, 0.0, 0
for k in sorted(r["stages"], key=int):
    s = r["stages"][k]
    n += new.get(s["label"], 0) - removed.get(s["label"], 0)
    layers += s["label"].startswith("layer")
    psteps += n * s["steps"]
    secs += s["wall_seconds"]
print(f"demo packing at np {np}: {r['pack_particles']} particles, {layers} layers, {r['steps']} steps, "
      f"{wall:.1f} s wall ({secs:.1f} s in the stages)")
print(f"  {psteps / secs:.3e} particle-steps/s, {r['steps'] / secs:.0f} steps/s")
print(f"  porosity {r['porosity']:.4f} (interior {r['porosity_interior']:.4f}), coordination {r['coordination_number']:.3f}, "
      f"fabric diagonal {r['fabric'][0]:.4f} {r['fabric'][4]:.4f} {r['fabric'][8]:.4f}")
print("  per stage: " + ", ".join(f"{s['label'].split(' (')[0]} {s['steps']} steps {s['wall_seconds']:.0f} s"
                                  for _, s in sorted(r["stages"].items(), key=lambda kv: int(kv[0]))))
PY
if [ "${FULL:-0}" = 1 ]; then
  steps=${FULL_STEPS:-5000}
  start=$(date +%s.%N)
  mpirun --oversubscribe -np "$np" "$fedem" "$here/inputs/pack-footing.opts" -out_dir "$out/full" \
    -pack_file "$out/full/packing.h5" -checkpoint_minutes 0 -fe_grid_layers 0 -pack_max_steps "$steps" \
    -pack_check_every "$steps" "$@" > "$out/full.log" 2>&1 || true
  end=$(date +%s.%N)
  grep -q "did not settle in $steps steps" "$out/full.log" || { tail -5 "$out/full.log"; exit 1; }
  cloud=$(grep -o '[0-9]* new particles' "$out/full.log" | tail -1 | cut -d' ' -f1)
  python3 -c "
w = $end - $start; n = $cloud; s = $steps
rate = n * s / w
print(f'full-scale first layer at np $np: {n} particles, {s} steps in {w:.1f} s (setup included): {rate:.3e} particle-steps/s')
# 15 layers of about 5e4 steps each, the sample growing to 244,000 (122,000 on average)
print(f'  the whole sample (15 layers x 5e4 to 1.3e5 steps x 1.22e5 particles): {15 * 5e4 * 1.22e5 / rate / 3600:.0f} to {15 * 1.3e5 * 1.22e5 / rate / 3600:.0f} h')
"
fi

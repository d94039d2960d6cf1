#!/usr/bin/env bash
# Does the coupled static answer depend on how the FE is stepped? The heap deck
# (inputs/heap-on-geogrid.opts: 2,000 grains on the clamped strip, 7.5e-6 s DE step) started from
# its landing state (tests/data/heap_landing.txt, the deck at step 24,000) and run until grains
# and grid are at rest, for several FE settings: n DE steps per FE interval, k FE steps per
# interval (sub-cycling), the automatic FE mass scale that makes n dt_DE / k stable, and
# mass-proportional damping scaled as 1/sqrt(mass scale) from the deck's 30/s at n = 10 (the same
# damping ratio for the strip's first mode in every setting). n = 1, k = 6 needs no mass scaling:
# the physical grid (the reference).
#
# For each setting: the final grid sag (max downward displacement), the final clamp reaction over
# grains + grid weight, and the DE steps each needed to come to rest: the first history row after
# which the sag stays within REST_TOL (default 1 %) of its final value and the clamp reaction
# within REST_TOL of the weight (rows every 500 steps, heap_history.csv); the costs (wall seconds
# of the stepping, of which FE steps and interface exchange, from summary.json).
# Usage: tools/bench_fe_mass.sh [NP] [STEPS] [SETTINGS...]   (SETTINGS as n:k, default
#        1:6 2:1 10:1 20:1 10:5 20:10; FEDEM=/path/to/fedem; REST_TOL=0.01)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fedem=${FEDEM:-$here/build/src/fedem}
np=${1:-2}
steps=${2:-90000}
shift 2 || shift $# || true
settings=${*:-1:6 2:1 10:1 20:1 10:5 20:10}
tol=${REST_TOL:-0.01}
out=${FEDEM_BENCH_DIR:-$(mktemp -d)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
deck=("$here/inputs/heap-on-geogrid.opts" -dem_particles_file "$here/tests/data/heap_landing.txt"
      -dem_output_every 0 -fe_output 0 -fe_mass_scaling auto -fe_damping fixed)
# The deck's mass scale at n = 10 (one DE step suffices to set it up).
mkdir -p "$out/probe"
mpirun --oversubscribe -np "$np" "$fedem" "${deck[@]}" -dem_steps 1 -out_dir "$out/probe" > "$out/probe/log.txt" 2>&1
s10=$(python3 -c "import json; print(json.load(open('$out/probe/summary.json'))['results']['fe_mass_scale'])")
for nk in $settings; do
  n=${nk%:*} k=${nk#*:}
  d=$out/n${n}_k$k
  mkdir -p "$d"
  # The setting's mass scale (the auto rule: s = max(1, (n dt_DE / k / (0.8 dt_FE_physical))^2)).
  s=$(python3 -c "print(max(1.0, $s10 * ($n / (10.0 * $k)) ** 2))")
  c=$(python3 -c "import math; print(30.0 * math.sqrt($s10 / $s))")
  echo "$c" > "$d/damping.txt"
  mpirun --oversubscribe -np "$np" "$fedem" "${deck[@]}" -fe_substeps "$n" -fe_subcycles "$k" \
    -fe_damping_coefficient "$c" -dem_steps "$steps" -heap_history_every 500 -out_dir "$d" > "$d/log.txt" 2>&1 ||
    { tail -3 "$d/log.txt"; exit 1; }
done
python3 - "$out" "$tol" $settings <<'PY'
import csv, json, sys
out, tol, settings = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
rows = []
for nk in settings:
    n, k = nk.split(":")
    d = f"{out}/n{n}_k{k}"
    top = json.load(open(f"{d}/summary.json"))
    r = top["results"]
    hist = list(csv.DictReader(open(f"{d}/heap_history.csv")))
    weight = r["particle_weight_N"] + r["grid_weight_N"]
    sag = [float(h["grid_max_sag_m"]) for h in hist]
    reac = [float(h["clamp_reaction_N"]) for h in hist]
    step = [int(h["step"]) for h in hist]
    def settled(values, final, scale):
        last = len(values)
        for i in range(len(values) - 1, -1, -1):
            if abs(values[i] - final) > tol * scale:
                break
            last = i
        return step[last] if last < len(values) else None
    rest_sag = settled(sag, sag[-1], abs(sag[-1]))
    rest_reac = settled(reac, weight, weight)
    phases = top.get("stepping_split_seconds", {})
    rows.append(dict(n=int(n), k=int(k), scale=r["fe_mass_scale"], fe_steps=r["fe_steps"], sag=sag[-1],
                     ratio=r["clamp_reaction_over_weight"], ub=r["unbalanced_force_ratio"],
                     res=r["fe_residual_ratio"], rest_sag=rest_sag, rest_reac=rest_reac,
                     wall=top["wall_seconds"]["stepping"], fe=phases.get("FE step", float("nan")),
                     ex=phases.get("IFACE exchange", float("nan")), steps=r["steps"],
                     c=float(open(f"{d}/damping.txt").read())))
ref = rows[0]
print(f"Heap on the clamped strip, {rows[0]['steps']} DE steps from the landing state; rest = sag within "
      f"{100 * tol:g} % of its final value and clamp reaction within {100 * tol:g} % of the weight, for good")
print(f"{'n':>3} {'k':>3} {'mass scale':>10} {'c (1/s)':>8} {'FE steps':>8} {'sag (mm)':>9} {'vs ref':>8} "
      f"{'R/W':>8} {'unbal.':>8} {'FE res.':>8} {'rest: sag':>10} {'R':>7} {'wall s':>7} {'FE s':>6} {'exch s':>6}")
for x in rows:
    print(f"{x['n']:3d} {x['k']:3d} {x['scale']:10.4g} {x['c']:8.1f} {x['fe_steps']:8d} {1e3 * x['sag']:9.5f} "
          f"{100 * (x['sag'] / ref['sag'] - 1):+7.2f}% {x['ratio']:8.5f} {x['ub']:8.1e} {x['res']:8.1e} "
          f"{str(x['rest_sag']):>10} {str(x['rest_reac']):>7} {x['wall']:7.1f} {x['fe']:6.1f} {x['ex']:6.1f}")
PY

#!/usr/bin/env bash
# Does the coupled static answer depend on how the FE is stepped? The heap deck
# (inputs/heap-on-geogrid.opts: 2,000 grains on the clamped strip, 7.5e-6 s DE step) started from
# its landing state (tests/data/heap_landing.txt, the deck at step 24,000). The strip is held rigid
# for HOLD DE steps (default 50,000) while the grains settle on it: that phase does not depend on
# the FE setting (the FE does not step), so every setting releases the same packing, and what
# follows isolates the FE stepping (a frictional packing's final state depends on its loading
# history: without the hold, settings that let the grid sag at different rates while the grains
# are still settling end 25 % apart in sag). Then, released, for several FE settings: n DE steps per FE interval, k FE steps per
# interval (sub-cycling), the automatic FE mass scale that makes n dt_DE / k stable, and
# mass-proportional damping scaled as 1/sqrt(mass scale) from the deck's 30/s at n = 10 (the same
# damping ratio for the strip's first mode in every setting). n = 1, k = 6 needs no mass scaling:
# the physical grid (the reference).
#
# For each setting: the final grid sag (max downward displacement), the final clamp reaction over
# grains + grid weight (and its mean and spread over the last fifth of the run: a grid that keeps
# rattling has a steady sag but a clamp reaction that swings), and the DE steps after the release
# each needed to come to rest: the first history row after which the sag stays within REST_TOL
# (default 1 %) of its final value and the clamp reaction within REST_TOL of the weight (rows
# every 500 steps, heap_history.csv); the costs (wall seconds of the whole stepping, of which FE
# steps and interface exchange, from summary.json).
# TABLE_ONLY=1 with FEDEM_BENCH_DIR=DIR prints the table of an earlier run's DIR.
# Usage: tools/bench_fe_mass.sh [NP] [STEPS] [SETTINGS...]   (SETTINGS as n:k or n:k:c to give the
#        damping coefficient c (1/s) instead of the rule above, default
#        10:1 2:1 20:1 10:5 20:10 1:6, the first the reference; STEPS default 110,000; FEDEM=/path/to/fedem; REST_TOL=0.01;
#        HOLD=50000)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fedem=${FEDEM:-$here/build/src/fedem}
source "$here/tools/bench_native.sh"
bench_check_native "$fedem"
np=${1:-2}
steps=${2:-110000}
hold=${HOLD:-50000}
shift 2 || shift $# || true
settings=${*:-10:1 2:1 20:1 10:5 20:10 1:6}
tol=${REST_TOL:-0.01}
out=${FEDEM_BENCH_DIR:-$(mktemp -d)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
deck=("$here/inputs/heap-on-geogrid.opts" -dem_particles_file "$here/tests/data/heap_landing.txt"
      -dem_output_every 0 -fe_output 0 -fe_mass_scaling auto -fe_damping_mode fixed)
if [ -z "${TABLE_ONLY:-}" ]; then
# The deck's mass scale at n = 10 (one DE step suffices to set it up).
mkdir -p "$out/probe"
mpirun --oversubscribe -np "$np" "$fedem" "${deck[@]}" -dem_steps 1 -out_dir "$out/probe" > "$out/probe/log.txt" 2>&1
s10=$(python3 -c "import json; print(json.load(open('$out/probe/summary.json'))['results']['fe_mass_scale'])")
for nk in $settings; do
  IFS=: read -r n k cset <<< "$nk"
  d=$out/n${n}_k$k${cset:+_c$cset}
  mkdir -p "$d"
  # The setting's mass scale (the auto rule: s = max(1, (n dt_DE / k / (0.8 dt_FE_physical))^2)).
  s=$(python3 -c "print(max(1.0, $s10 * ($n / (10.0 * $k)) ** 2))")
  c=${cset:-$(python3 -c "import math; print(30.0 * math.sqrt($s10 / $s))")}
  echo "$c" > "$d/damping.txt"
  mpirun --oversubscribe -np "$np" "$fedem" "${deck[@]}" -fe_interval "$n" -fe_subcycles "$k" \
    -fe_damping_coefficient "$c" -dem_steps "$steps" -iface_hold_steps "$hold" -heap_history_every 500 \
    -out_dir "$d" > "$d/log.txt" 2>&1 ||
    { tail -3 "$d/log.txt"; exit 1; }
done
fi
python3 - "$out" "$tol" "$hold" $settings <<'PY'
import csv, json, sys
out, tol, hold, settings = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
rows = []
for nk in settings:
    n, k, *c = nk.split(":")
    d = f"{out}/n{n}_k{k}" + (f"_c{c[0]}" if c else "")
    top = json.load(open(f"{d}/summary.json"))
    r = top["results"]
    hist = [h for h in csv.DictReader(open(f"{d}/heap_history.csv")) if int(h["step"]) > hold]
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
        return step[last] - hold if last < len(values) else None
    rest_sag = settled(sag, sag[-1], abs(sag[-1]))
    rest_reac = settled(reac, weight, weight)
    phases = top.get("stepping_split_seconds", {})
    tail = reac[len(reac) * 4 // 5:]
    rows.append(dict(n=int(n), k=int(k), scale=r["fe_mass_scale"], fe_steps=r["fe_steps"], sag=sag[-1],
                     ratio=r["clamp_reaction_over_weight"], ub=r["unbalanced_force_ratio"],
                     res=r["fe_residual_ratio"], rest_sag=rest_sag, rest_reac=rest_reac,
                     wall=top["wall_seconds"]["stepping"], fe=phases.get("FE step", float("nan")),
                     ex=phases.get("IFACE exchange", float("nan")), steps=r["steps"],
                     c=float(open(f"{d}/damping.txt").read()), mean=sum(tail) / len(tail) / weight,
                     spread=(max(tail) - min(tail)) / weight))
ref = rows[0]
print(f"Heap on the clamped strip from the landing state: held {hold} DE steps, released, {rows[0]['steps']} in "
      f"all; rest = sag within {100 * tol:g} % of its final value and clamp reaction within {100 * tol:g} % of the "
      f"weight W, for good (DE steps after the release; None: not by the end)")
print(f"{'n':>3} {'k':>3} {'mass scale':>10} {'c (1/s)':>8} {'FE steps':>8} {'sag (mm)':>9} {'vs ref':>8} "
      f"{'R/W':>8} {'mean R/W':>8} {'spread':>7} {'unbal.':>8} {'FE res.':>8} {'rest: sag':>10} {'R':>7} {'wall s':>7} "
      f"{'FE s':>6} {'exch s':>6}")
for x in rows:
    print(f"{x['n']:3d} {x['k']:3d} {x['scale']:10.4g} {x['c']:8.1f} {x['fe_steps']:8d} {1e3 * x['sag']:9.5f} "
          f"{100 * (x['sag'] / ref['sag'] - 1):+7.2f}% {x['ratio']:8.5f} {x['mean']:8.5f} {x['spread']:7.1e} {x['ub']:8.1e} "
          f"{x['res']:8.1e} "
          f"{str(x['rest_sag']):>10} {str(x['rest_reac']):>7} {x['wall']:7.1f} {x['fe']:6.1f} {x['ex']:6.1f}")
PY

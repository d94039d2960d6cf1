# shellcheck shell=bash
# Sourced by the benchmark scripts: which bed (a settled packing) they run on.
#   bench_bed SCRIPT [FILE]: prints FILE if given (it must exist); else the default, the first of
#   $FEDEM_BENCH_DIR/packing_245k.txt.gz and the project's shared packing beside the repository
#   (../shared/bench/packing_245k.txt.gz) that exists. A bed is fedem's particle text ("x y z r",
#   may be .gz) sorted by height, so that its first N lines are a settled bed of N particles.
bench_bed() {
  local script=$1 file=${2:-}
  local repo
  repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  if [ -n "$file" ]; then
    [ -f "$file" ] || { echo "$script: no bed file '$file'" >&2; return 1; }
    echo "$file"
    return 0
  fi
  for f in ${FEDEM_BENCH_DIR:+"$FEDEM_BENCH_DIR/packing_245k.txt.gz"} "$repo/../shared/bench/packing_245k.txt.gz"; do
    [ -f "$f" ] && { echo "$f"; return 0; }
  done
  echo "$script: give a bed file (a settled packing, 'x y z r' per line sorted by height; .gz is fine) as the first argument" >&2
  return 1
}

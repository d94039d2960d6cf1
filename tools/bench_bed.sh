# shellcheck shell=bash
# Sourced by the benchmark scripts: which bed (a settled packing) they run on.
#   bench_bed SCRIPT [FILE]: prints FILE if given (it must exist); else
#   $FEDEM_BENCH_DIR/packing_245k.txt.gz if that exists (the benchmark bed: 245,000 settled spheres
#   of the footing sand). A bed is fedem's particle text ("x y z r",
#   may be .gz) sorted by height, so that its first N lines are a settled bed of N particles.
bench_bed() {
  local script=$1 file=${2:-}
  if [ -n "$file" ]; then
    [ -f "$file" ] || { echo "$script: no bed file '$file'" >&2; return 1; }
    echo "$file"
    return 0
  fi
  local f=${FEDEM_BENCH_DIR:+$FEDEM_BENCH_DIR/packing_245k.txt.gz}
  [ -n "$f" ] && [ -f "$f" ] && { echo "$f"; return 0; }
  echo "$script: give a bed file (a settled packing, 'x y z r' per line sorted by height; .gz is fine) as the first argument" >&2
  return 1
}

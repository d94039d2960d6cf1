# shellcheck shell=bash disable=SC2154  # fedem, mpiexec, python, here and dir are the caller's
# Shared by the checkpoint test scripts (sourced). Runs of the real fedem on the 4,000-particle
# bed; the deck's options come after "--" on the script's command line.
#   run NP NAME OPTIONS...: fedem at NP ranks into $dir/NAME (and $dir/NAME.txt, $dir/NAME.log)
#   same_export A B WHAT:    the exported particle files are byte-identical
#   same_state A B [--same-ranks] WHAT: the final checkpoints' DEM state is bitwise identical
set -euo pipefail
fail() { echo "FAIL: $*"; exit 1; }
run() {
  local np=$1 name=$2
  shift 2
  "$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$dir/$name" -dem_export_file "$dir/$name.txt" \
    > "$dir/$name.log" 2>&1 || { cat "$dir/$name.log"; fail "fedem exited non-zero ($name)"; }
}
same_export() {
  cmp -s "$1" "$2" || fail "$3: final particles differ: $(cmp "$1" "$2" | head -1)"
  echo "ok: $3: final particles byte-identical"
}
same_state() {
  local a=$1 b=$2 what=$3
  shift 3
  local rc=0
  "$python" "$here/compare_state.py" "$a" "$b" "$@" || rc=$?
  # Not comparing is not passing: without h5py the test cannot show what it claims.
  [ $rc -eq 3 ] && fail "$what: $python has no h5py (Debian: python3-h5py), the final states were not compared"
  [ $rc -eq 0 ] || fail "$what: final states differ"
  echo "ok: $what: final DEM state (x, v, w, x_ref, rot, x_build, contact histories) bitwise identical"
}
# "[checkpoint] step S: FILE, ... lists of step L, rebuild pending: yes|no" -> "S FILE L yes|no"
checkpoint_lines() {
  sed -nE 's/^\[checkpoint\] step ([0-9]+): ([^,]+), .*lists of step ([0-9]+), rebuild pending: (yes|no)$/\1 \2 \3 \4/p' "$1"
}

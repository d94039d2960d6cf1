#!/usr/bin/env bash
# Runs the footing fixture: fedem at NP ranks into OUT (its log in OUT.log), which must exit 0;
# then checks its curve (check_curve.py) unless CHECK=0.
# Usage: [CHECK=0] [CHECK_ARGS="check_curve.py options"] run.sh FEDEM MPIEXEC NP OUT PYTHON -- fedem options...
set -u
here=$(cd "$(dirname "$0")" && pwd)
fedem=$1 mpiexec=$2 np=$3 out=$4 python=$5
shift 6
rm -rf "$out" "$out.log"
mkdir -p "$(dirname "$out")"
start=$(date +%s)
"$mpiexec" --oversubscribe -np "$np" "$fedem" "$@" -out_dir "$out" > "$out.log" 2>&1 </dev/null || {
  tail -30 "$out.log"
  echo "FAIL: fedem exited non-zero at np $np (log $out.log)"
  exit 1
}
grep -v 'steps/s' "$out.log" | tail -6
echo "np $np: $(($(date +%s) - start)) s"
[ "${CHECK:-1}" = 0 ] && exit 0
# shellcheck disable=SC2086  # CHECK_ARGS: words
"$python" "$here/check_curve.py" "$out" ${CHECK_ARGS:-}

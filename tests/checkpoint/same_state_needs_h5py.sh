#!/usr/bin/env bash
# common.sh's same_state must fail, not pass, when the Python it is given cannot import h5py
# (it used to print "skip" and pass without comparing anything). The Python here is the real
# one with its site packages switched off (-S), so h5py is out of its reach.
set -u
here=$(cd "$(dirname "$0")" && pwd)
work=$1
mkdir -p "$work"
stub="$work/python_without_h5py"
printf '#!/bin/sh\nexec python3 -S "$@"\n' > "$stub"
chmod +x "$stub"
out=$(python="$stub" here="$here" bash -c 'source "$here/common.sh"; same_state a.h5 b.h5 "two states"' 2>&1)
rc=$?
echo "$out"
[ $rc -ne 0 ] || { echo "FAIL: same_state passed without h5py"; exit 1; }
grep -q "has no h5py" <<<"$out" || { echo "FAIL: the failure does not say that h5py is missing"; exit 1; }
echo "ok: same_state fails without h5py"

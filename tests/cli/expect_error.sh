#!/usr/bin/env bash
# Bad-input test: the command must exit non-zero, print a line matching REGEX, and leave no
# output files (no summary.json, no HDF5) in OUTDIR.
# Usage: expect_error.sh REGEX OUTDIR command...
set -u
regex=$1 out=$2
shift 2
rm -rf "$out"
log=$("$@" 2>&1 </dev/null)
rc=$?
status=0
if [ $rc -eq 0 ]; then
  echo "FAIL: exit code 0, expected an error"; status=1
fi
if ! grep -Eq -- "$regex" <<<"$log"; then
  echo "FAIL: no line matches /$regex/"; status=1
fi
if [ -d "$out" ] && [ -n "$(find "$out" -name 'summary.json' -o -name '*.h5' -o -name '*.txt' | head -1)" ]; then
  echo "FAIL: output was written to $out"; status=1
fi
echo "--- output (exit $rc) ---"
echo "$log" | grep -v "^---\|^Primary job\|^a non-zero\|^mpirun detected\|^the job\|^  Process name\|^  Exit code\|^$" | head -5
exit $status

#!/usr/bin/env bash
# The deliberately failing MPI test must end with a non-zero exit within LIMIT seconds (not hang)
# and print its failure.
# Usage: expect_abort.sh LIMIT MPIEXEC NP BINARY
set -u
limit=$1 mpiexec=$2 np=$3 binary=$4
start=$(date +%s)
log=$(timeout "$limit" "$mpiexec" --oversubscribe -np "$np" "$binary" 2>&1 </dev/null)
rc=$?
echo "$log" | grep -E "rank|FAILED|deliberate" | head -6
status=0
[ $rc -eq 124 ] && { echo "FAIL: still running after $limit s (a hang)"; status=1; }
[ $rc -eq 0 ] && { echo "FAIL: exit code 0"; status=1; }
grep -q "deliberate failure on the last rank" <<<"$log" || { echo "FAIL: the failure was not printed"; status=1; }
echo "exit code $rc after $(( $(date +%s) - start )) s"
exit $status

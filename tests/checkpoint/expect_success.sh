#!/usr/bin/env bash
# The command must exit 0 and print a line matching REGEX.
# Usage: expect_success.sh REGEX command...
set -u
regex=$1
shift
log=$("$@" 2>&1 </dev/null)
rc=$?
echo "$log" | head -8
[ $rc -eq 0 ] || { echo "FAIL: exit code $rc"; exit 1; }
grep -Eq -- "$regex" <<<"$log" || { echo "FAIL: no line matches /$regex/"; exit 1; }

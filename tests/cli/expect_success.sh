#!/usr/bin/env bash
# A run that must succeed: exit code 0 (ctest's PASS_REGULAR_EXPRESSION alone ignores it, so a
# crash after the expected line would pass), a line matching every REGEX, and every summary
# check true.
# Usage: expect_success.sh [-e REGEX]... [-s SUMMARY.json PYTHON-EXPRESSION]... -- command...
#   -s: the expression is evaluated with summary.json's keys as variables (tests/cli/check_summary.py).
set -u
here=$(cd "$(dirname "$0")" && pwd)
regexes=() summaries=() exprs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case $1 in
    -e) regexes+=("$2"); shift 2 ;;
    -s) summaries+=("$2"); exprs+=("$3"); shift 3 ;;
    *) echo "expect_success.sh: unknown argument $1"; exit 2 ;;
  esac
done
shift
log=$("$@" 2>&1 </dev/null)
rc=$?
status=0
[ $rc -eq 0 ] || { echo "FAIL: exit code $rc"; status=1; }
for r in "${regexes[@]}"; do
  grep -Eq -- "$r" <<<"$log" || { echo "FAIL: no line matches /$r/"; status=1; }
done
for k in "${!summaries[@]}"; do
  python3 "$here/check_summary.py" "${summaries[$k]}" "${exprs[$k]}" || status=1
done
echo "--- output (exit $rc, last lines) ---"
echo "$log" | tail -8
exit $status

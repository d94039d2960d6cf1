#!/usr/bin/env bash
# A real ParaView opens the contact network of a run (the stage file network_final.xdmf and the
# snapshot series contacts.xdmf) and draws it (skipped, exit 77, without pvpython or xvfb-run).
# Debian's ParaView 5.11 under xvfb-run aborted at exit about once in ten runs here: a run that
# fails is repeated once before the test fails.
# Usage: check_network_paraview.sh TOOLS_DIR RUN_DIR
set -uo pipefail
tools=$1 run=$2
command -v pvpython >/dev/null && command -v xvfb-run >/dev/null ||
  { echo "SKIP: needs pvpython and xvfb-run (apt-get install paraview python3-paraview xvfb)"; exit 77; }
status=0
for xdmf in network_final.xdmf contacts.xdmf; do
  png=$run/${xdmf%.xdmf}.png
  rm -f "$png"
  xvfb-run -a pvpython "$tools/network_screenshot.py" "$run/$xdmf" "$png" --width 800 ||
    xvfb-run -a pvpython "$tools/network_screenshot.py" "$run/$xdmf" "$png" --width 800
  size=$(stat -c %s "$png" 2>/dev/null || echo 0)
  if [ "$size" -lt 20000 ]; then
    echo "FAIL: $png missing or nearly empty ($size bytes)"; status=1
  fi
done
exit $status

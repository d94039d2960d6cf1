#!/usr/bin/env bash
# The README's measurement pictures from the runs of the packing and footing studies, into
# docs/images/, plus the fabric table (markdown) on stdout:
#   fabric_roses_packing.png     contact-orientation roses of the packing (plot_fabric.py)
#   stress_map_footing.png       Love-Weber s_zz and s_xx under the footing (plot_fields.py)
#   stress_profile_footing.png   the vertical stress profile under the footing's centre line
#   force_network_footing.png    the contact force network in ParaView (network_screenshot.py)
# The runs must have asked for them, e.g. (stage labels as the decks name them):
#   packing: -measure_fabric_at "PACKED"
#   footing: -measure_stress_at "LOADED" -measure_stress_box 0.05,0.3,0.025
#            -measure_stress_profile 0.55,0.15 -measure_network_at "LOADED"
# Usage: tools/readme_pictures.sh PACKING_OUT_DIR PACKED FOOTING_OUT_DIR LOADED [IMAGES=docs/images]
# Needs python3-matplotlib; the network picture needs paraview, python3-paraview and xvfb.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
[ $# -ge 4 ] || { sed -n '2,14p' "$0"; exit 1; }
pack=$1 packed=$2 foot=$3 loaded=$4
images=${5:-$here/docs/images}
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
mkdir -p "$images"
stage() { "$python" -c "import sys; sys.path.insert(0, '$here/tools'); import measure_csv; print(measure_csv.stage_file(sys.argv[1]))" "$1"; }
p=$(stage "$packed") l=$(stage "$loaded")
"$python" "$here/tools/plot_fabric.py" "$pack" "$packed" -o "$images/fabric_roses_packing.png"
"$python" "$here/tools/plot_fields.py" "$foot" "$loaded" > /dev/null
cp "$foot/stress_$l.png" "$images/stress_map_footing.png"
cp "$foot/stress_profile_$l.png" "$images/stress_profile_footing.png"
echo "$images/stress_map_footing.png"
echo "$images/stress_profile_footing.png"
if command -v pvpython >/dev/null && command -v xvfb-run >/dev/null; then
  # An explicit screen with GLX: with xvfb-run's defaults pvpython aborted opening its window.
  xvfb-run -a -s "-screen 0 1920x1080x24 +extension GLX +render" pvpython "$here/tools/network_screenshot.py" "$foot/network_$l.xdmf" "$images/force_network_footing.png" \
    --width 1600
else
  echo "readme_pictures.sh: no pvpython/xvfb-run: the force network picture is left out" >&2
fi
# The fabric table of the packing (docs/model.md: an isotropic packing has Phi_xx ~ Phi_yy ~ 0.33, Phi_zz ~ 0.34).
"$python" -c "
import sys; sys.path.insert(0, '$here/tools'); import measure_csv
c, _ = measure_csv.read('$pack/fabric_$p.csv')
v = {k: c[k][0] for k in c}
print('| contacts | Phi_xx | Phi_yy | Phi_zz | Phi_xy | Phi_xz | Phi_yz | principal values |')
print('|---|---|---|---|---|---|---|---|')
print('| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f, %.3f, %.3f |' % (v['contacts'], v['phi_xx'], v['phi_yy'],
      v['phi_zz'], v['phi_xy'], v['phi_xz'], v['phi_yz'], v['eig_1'], v['eig_2'], v['eig_3']))
"

#!/usr/bin/env bash
# The layers of src/ (docs/design.md, "Modules"): a file may include its own layer's headers and
# those of the layers below it, never an upper layer's:
#   mpi <- io <- dem, fem <- coupling <- app <- studies     (dem and fem never include each other)
# The build enforces the same (each layer's library sees only the headers below it); this check
# needs no build and names every offending line. Usage: tools/check_layers.sh  (exit 1 on any)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
declare -A below=(
  [mpi]=""
  [io]="mpi"
  [dem]="io mpi"
  [fem]="io mpi"
  [coupling]="dem fem io mpi"
  [app]="coupling dem fem io mpi"
  [studies]="app coupling dem fem io mpi"
)
status=0
for layer in mpi io dem fem coupling app studies; do
  [ -d "$here/src/$layer" ] || { echo "check_layers: src/$layer is missing" >&2; status=1; continue; }
  while IFS= read -r hit; do
    inc=$(sed -E 's/^[^:]*:[0-9]+:[[:space:]]*#[[:space:]]*include[[:space:]]*"([A-Za-z_]+)\/.*/\1/' <<<"$hit")
    case " $layer ${below[$layer]} " in
      *" $inc "*) ;;
      *) echo "${hit#"$here"/}: layer '$layer' includes '$inc/' (an upper or sibling layer)" >&2; status=1 ;;
    esac
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[A-Za-z_]+/' "$here/src/$layer" || true)
done
# A directory of src/ that is not a layer would escape the check.
for d in "$here"/src/*/; do
  name=$(basename "$d")
  [ -n "${below[$name]+x}" ] || { echo "check_layers: src/$name is not a known layer" >&2; status=1; }
done
[ $status -eq 0 ] && echo "check_layers: every include of src/ points down the layers"
exit $status

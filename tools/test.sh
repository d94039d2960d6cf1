#!/usr/bin/env bash
# Setup (idempotent), then the whole test suite through ctest.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# Our own code builds without a warning: -Werror (FEDEM_WERROR) in the suite's build.
FEDEM_CMAKE_ARGS="-DFEDEM_WERROR=ON ${FEDEM_CMAKE_ARGS:-}" "$here/tools/setup.sh"
# Open MPI refuses to run as root unless told; CI runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Code style (.clang-format at the root): a changed file must be formatted.
(cd "$here" && git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror) \
  || { echo "test.sh: run clang-format -i on the files above" >&2; exit 1; }
# The layers of src/ (docs/design.md): no #include of an upper layer's header.
"$here/tools/check_layers.sh"
cd "${FEDEM_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j 2 "$@"

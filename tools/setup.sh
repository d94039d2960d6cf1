#!/usr/bin/env bash
# Idempotent setup: Debian packages, CMake configure + build (both cores), install `fedem` on the PATH.
# Usage: tools/setup.sh            (build dir: build/, install prefix: /usr/local or $FEDEM_PREFIX)
# The build is portable; for benchmarks: FEDEM_CMAKE_ARGS=-DFEDEM_NATIVE=ON tools/setup.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FEDEM_BUILD_DIR:-$here/build}
prefix=${FEDEM_PREFIX:-/usr/local}

packages=(build-essential cmake pkg-config git petsc-dev libopenmpi-dev openmpi-bin libeigen3-dev
          libhdf5-openmpi-dev libmetis-dev libgtest-dev clang-format python3 python3-numpy python3-h5py
          python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "fedem setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# FEDEM_CMAKE_ARGS: more configure options (tools/test.sh: -DFEDEM_WERROR=ON).
# shellcheck disable=SC2086
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" ${FEDEM_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
if [ -w "$prefix/bin" ] || [ "$(id -u)" -eq 0 ]; then
  cmake --install "$build" >/dev/null
else
  sudo cmake --install "$build" >/dev/null
fi
echo "fedem setup: $(command -v fedem || echo "$prefix/bin/fedem") is installed"

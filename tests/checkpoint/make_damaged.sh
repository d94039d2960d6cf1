#!/usr/bin/env bash
# Damaged copies of the np = 2 reference run's step-1,000 checkpoint for the bad_input_restart_*
# tests: the first half only, 4 KiB overwritten in the middle, and format version 99.
# Usage: make_damaged.sh WORK PYTHON
set -euo pipefail
work=$1 python=$2
src=$work/np2/full/checkpoints/ckpt_000001000.h5
dir=$work/damaged
rm -rf "$dir"
mkdir -p "$dir"
size=$(stat -c %s "$src")
head -c $(( size / 2 )) "$src" > "$dir/truncated.h5"
cp "$src" "$dir/garbage.h5"
head -c 4096 /dev/zero | tr '\0' 'Z' | dd of="$dir/garbage.h5" bs=4096 seek=$(( size / 2 )) oflag=seek_bytes \
  conv=notrunc status=none
cp "$src" "$dir/version.h5"
"$python" -c "import h5py; h5py.File('$dir/version.h5', 'r+').attrs.modify('fedem_checkpoint_version', 99)" \
  || { echo "make_damaged.sh: needs h5py (Debian's python3-h5py)"; exit 1; }
ls -l "$dir"

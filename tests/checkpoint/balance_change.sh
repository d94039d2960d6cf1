#!/usr/bin/env bash
# The slab balancing steers the decomposition, not the results: the np = 2 reference run resumed
# from its step-1,000 checkpoint with time-weighted slabs rebalanced at every rebuild (the
# reference balanced by counts) may change it without -restart_allow_changes, says nothing about
# it, and ends with the uninterrupted run's particles and DEM state, bit for bit.
# Usage: balance_change.sh FEDEM MPIEXEC WORK PYTHON -- deck options...
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=tests/checkpoint/common.sh disable=SC2034  # the variables are common.sh's
source "$here/common.sh"
fedem=$1 mpiexec=$2 work=$3 python=$4
shift 5
ref=$work/np2
dir=$work/balance_change
rm -rf "$dir"
mkdir -p "$dir"
run 2 resumed "$@" -restart "$ref/full/checkpoints/ckpt_000001000.h5" -checkpoint_every 2000 \
  -dem_balance_weight time -dem_balance_every 1 -dem_balance_tol 1.0
! grep -q "warning" "$dir/resumed.log" || fail "a warning for a run-control option: $(grep warning "$dir/resumed.log")"
same_export "$ref/full.txt" "$dir/resumed.txt" "resumed with time-weighted slabs"
same_state "$ref/full/checkpoints/ckpt_000002000.h5" "$dir/resumed/checkpoints/ckpt_000002000.h5" \
  "resumed with time-weighted slabs"

#!/usr/bin/env bash
# The fault campaign of issue #20 (README, Faults): the default mission (the full stack:
# S-UKF-LG estimate, stereo OctoMap, frontier_prediction horizon) flown in lockstep with one
# run-time fault per setting, RUNS seeds each (default 20), and the same without a fault; the
# LIDAR dropout on the same mission with a LIDAR map (the default mission has no LIDAR). Every
# run is deterministic: the same seeds give the same table on any machine.
#
#   scripts/experiments/faults.sh OUTDIR [JOBS]
#
# Then: python3 scripts/experiments/fault_table.py OUTDIR (the README table; it also checks
# that every run's outputs are complete and parse). A campaign whose table.json exists is
# skipped. AEROBAT_BIN picks the binary (default build/release/apps/aerobat).
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:?usage: faults.sh OUTDIR [JOBS]}"
jobs="${2:-2}"
runs="${RUNS:-20}"
BIN="${AEROBAT_BIN:-build/release/apps/aerobat}"
M=config/missions/default.yaml

# 10 s into the ~34 s lap, in the first left corner for most seeds.
STEREO_FAULTS="none"
STEREO_FAULTS+=",camera_blackout:at=10:for=1"
STEREO_FAULTS+=",imu_spike:at=10:accel=20:gyro=2"
STEREO_FAULTS+=",imu_bias_step:at=10:accel=0.3:gyro=0.03"
STEREO_FAULTS+=",frame_delay:at=10:for=2:ms=150"
STEREO_FAULTS+=",planner_infeasible:at=10:cycles=5"
STEREO_FAULTS+=",sim_stall:at=10:ms=200"
LIDAR_FAULTS="none,lidar_dropout:at=10:for=1"

campaign() {  # name args...
  local name="$1"
  shift
  if [ -f "$out/$name/table.json" ]; then
    echo "faults: $name done already ($out/$name)"
    return
  fi
  echo "faults: $name ($(date +%T))"
  nice "$BIN" campaign "$M" --runs "$runs" --seed 1 --jobs "$jobs" --out "$out/$name" "$@" > "$out/$name.log" 2>&1
}

mkdir -p "$out"
campaign stereo --vary "faults=$STEREO_FAULTS"
campaign lidar --set sensor=lidar --vary "faults=$LIDAR_FAULTS"
echo "faults: done ($(date +%T)); python3 scripts/experiments/fault_table.py $out"

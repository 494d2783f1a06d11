#!/usr/bin/env bash
# The procedural benchmark of issue #19: generate COUNT worlds from SEED (tuning set: seed 1,
# reporting set: seed 1000, 30 each), then fly every world's mission RUNS times (seeds 1..RUNS)
# in lockstep with a campaign per world, and print the success per world and per tag.
#
#   scripts/experiments/worlds.sh OUTDIR [SEED] [COUNT] [RUNS] [--set key=value]...
#
# The missions default to known map + true state (LIDAR sensor); extra arguments go to every
# campaign, e.g. `--set map=observed --set planner.horizon=frontier_midpoint` for LIDAR + true
# state. JOBS (default 2) runs at a time; a world whose campaign has a table.json is skipped.
# AEROBAT_BIN picks the binary (default build/release/apps/aerobat). Then:
#   python3 scripts/experiments/worlds_table.py OUTDIR
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:?usage: worlds.sh OUTDIR [SEED] [COUNT] [RUNS] [--set key=value]...}"
seed="${2:-1}"
count="${3:-30}"
runs="${4:-3}"
shift $(( $# < 4 ? $# : 4 ))
jobs="${JOBS:-2}"
BIN="${AEROBAT_BIN:-build/release/apps/aerobat}"
mkdir -p "$out/runs"
if [ ! -f "$out/worlds/index.yaml" ]; then
  "$BIN" worlds generate --seed "$seed" --count "$count" --out "$out/worlds" > "$out/generate.log"
fi
for m in "$out"/worlds/*.mission.yaml; do
  name=$(basename "$m" .mission.yaml)
  if [ -f "$out/runs/$name/table.json" ]; then continue; fi
  echo "worlds: $name ($(date +%T))"
  nice -n 10 "$BIN" campaign "$m" --runs "$runs" --seed 1 --jobs "$jobs" --out "$out/runs/$name" "$@" \
    > "$out/runs/$name.log" 2>&1 || echo "worlds: $name campaign exited $?"
done
python3 scripts/experiments/worlds_table.py "$out"

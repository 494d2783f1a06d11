#!/usr/bin/env bash
# The perception-aware planning experiments of issue #17 (docs/perception.md): lockstep
# campaigns with and without the visibility cost (thesis §5.3, §5.4 and a feature-scarcity
# sweep). Every run is deterministic: the same seeds give the same table on any machine.
#
#   scripts/experiments/perception.sh OUTDIR [JOBS] [PART...]
#
# PARTS: s53 (hallway, ukf, known map, seeds 1-50, four arms), s54 (straight hallway, one
# feature patch, camera 100 Hz, seeds 1-S54_RUNS, default 50), default (default mission, seeds
# 1-30), scarcity_<world>[_<config>] for world hallway or sbend and config known (ukf + known
# map), lidar (ukf + LIDAR map) or full (ukf + stereo map + frontier_midpoint):
# patch_fraction 1, 0.3, 0.1, 0.03 x with/without, seeds 1-SCARCITY_RUNS (default 20); without
# a config all three. No PART: all of them. A part whose table.json exists is skipped.
# Then: python3 scripts/experiments/perception_tables.py OUTDIR
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:?usage: perception.sh OUTDIR [JOBS] [PART...]}"
jobs="${2:-2}"
shift $(( $# >= 2 ? 2 : 1 ))
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(s53 default s54 scarcity_hallway scarcity_sbend)
BIN="${AEROBAT_BIN:-build/release/apps/aerobat}"
M=config/missions

campaign() {  # name mission args...
  local name="$1" mission="$2"
  shift 2
  if [ -f "$out/$name/table.json" ]; then
    echo "perception: $name done already ($out/$name)"
    return
  fi
  echo "perception: $name"
  "$BIN" campaign "$mission" --jobs "$jobs" --out "$out/$name" "$@" > "$out/$name.log" 2>&1
}

scarcity() {  # world-mission tag [config...]
  local mission="$1" tag="$2"
  shift 2
  local configs=("$@")
  [ ${#configs[@]} -gt 0 ] || configs=(known lidar full)
  local runs="${SCARCITY_RUNS:-20}"
  local vary=(--vary world_texture.patch_fraction=1,0.3,0.1,0.03 --vary planner.visibility_cost=0,1)
  for config in "${configs[@]}"; do
    case "$config" in
      known) campaign "scarcity_${tag}_known" "$mission" --runs "$runs" --seed 1 --set estimator=ukf --set map=known \
               "${vary[@]}" ;;
      lidar) campaign "scarcity_${tag}_lidar" "$mission" --runs "$runs" --seed 1 --set estimator=ukf \
               --set map=observed --set sensor=lidar --set planner.horizon=frontier_midpoint "${vary[@]}" ;;
      full) campaign "scarcity_${tag}_full" "$mission" --runs "$runs" --seed 1 --set estimator=ukf \
              --set map=observed --set sensor=stereo --set planner.horizon=frontier_midpoint "${vary[@]}" ;;
      *) echo "perception: unknown configuration '$config'" >&2; exit 2 ;;
    esac
  done
}

mkdir -p "$out"
for part in "${parts[@]}"; do
  case "$part" in
    s53)
      campaign s53_cost "$M/hallway.yaml" --runs 50 --seed 1 --set estimator=ukf --vary planner.visibility_cost=0,1
      # The thesis' conditions: plain eq. 5.2 (no timing hold) capped at 5 iterations, and uncapped.
      campaign s53_plain "$M/hallway.yaml" --runs 50 --seed 1 --set estimator=ukf \
        --set planner.visibility.enabled=true --set planner.visibility.speed_band_mps=0 \
        --vary planner.visibility.max_iterations=5,60
      ;;
    s54) campaign s54 "$M/straight_one_patch.yaml" --runs "${S54_RUNS:-50}" --seed 1 --vary planner.visibility_cost=0,1 ;;
    default) campaign default "$M/default.yaml" --runs 30 --seed 1 --vary planner.visibility_cost=0,1 ;;
    scarcity_hallway) scarcity "$M/hallway.yaml" hallway ;;
    scarcity_hallway_*) scarcity "$M/hallway.yaml" hallway "${part#scarcity_hallway_}" ;;
    scarcity_sbend) scarcity "$M/s_bend.yaml" sbend ;;
    scarcity_sbend_*) scarcity "$M/s_bend.yaml" sbend "${part#scarcity_sbend_}" ;;
    *) echo "perception: unknown part '$part'" >&2; exit 2 ;;
  esac
done
echo "perception: all done in $out"

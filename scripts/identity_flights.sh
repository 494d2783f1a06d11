#!/usr/bin/env bash
# The fixed set of lockstep flights that proves a refactor changed no behaviour.
#
#   scripts/identity_flights.sh run BINARY OUTDIR [JOBS]   fly the set with BINARY into OUTDIR
#   scripts/identity_flights.sh compare DIR_A DIR_B        compare two sets' outputs
#
# The set covers every estimator (truth, imu, ukf), sensor (lidar, stereo), map mode (known,
# observed), horizon rule (time, frontier_midpoint, frontier_prediction), map prediction, an
# injected overrun, and every shipped world. `compare` checks trajectory.csv and map.bt of each
# flight byte for byte and plans.csv without its wall-time columns (the machine's timing, not
# the flight's behaviour); events.jsonl, run.json and summary.json are compared as parsed JSON
# (scripts/json_compare.py: every key of DIR_A's file in DIR_B's with an equal value, numbers
# as the doubles they denote however they were printed), without the measured values
# (events' `exec_ms`; summary.json's execution, solve and update times). It lists every flight
# that differs and exits non-zero if any does. The CSV files are compared on the columns of
# DIR_A's header, by name, so a set flown before columns were added still compares with one
# flown after (outputs are extended, never renamed).
set -euo pipefail

cd "$(dirname "$0")/.."
M=config/missions

# name | mission | extra arguments (seed first)
FLIGHTS=(
  "hall_known_lidar_s1|$M/hallway.yaml|--seed 1"
  "hall_known_lidar_s2|$M/hallway.yaml|--seed 2"
  "hall_known_imu_s1|$M/hallway.yaml|--seed 1 --set estimator=imu"
  "hall_known_ukf_s1|$M/hallway.yaml|--seed 1 --set estimator=ukf"
  "hall_known_ukf_s2|$M/hallway.yaml|--seed 2 --set estimator=ukf"
  "hall_obs_lidar_time_s1|$M/hallway.yaml|--seed 1 --set map=observed --set planner.horizon=time"
  "hall_obs_lidar_time_pred_s1|$M/hallway.yaml|--seed 1 --set map=observed --set planner.horizon=time --set planner.prediction_s=0.1"
  "hall_obs_lidar_mid_s1|$M/hallway.yaml|--seed 1 --set map=observed --set planner.horizon=frontier_midpoint"
  "hall_obs_lidar_pred_s1|$M/hallway.yaml|--seed 1 --set map=observed --set planner.horizon=frontier_prediction"
  "hall_obs_stereo_mid_s1|$M/hallway.yaml|--seed 1 --set map=observed --set sensor=stereo --set planner.horizon=frontier_midpoint"
  "hall_obs_stereo_mid_s2|$M/hallway.yaml|--seed 2 --set map=observed --set sensor=stereo --set planner.horizon=frontier_midpoint"
  "hall_obs_stereo_pred_s1|$M/hallway.yaml|--seed 1 --set map=observed --set sensor=stereo --set planner.horizon=frontier_prediction"
  "hall_obs_stereo_time_pred_s3|$M/hallway.yaml|--seed 3 --set map=observed --set sensor=stereo --set planner.horizon=time --set planner.prediction_s=0.05"
  "hall_ch7_ukf_stereo_mid_s1|$M/hallway.yaml|--seed 1 --set map=observed --set sensor=stereo --set estimator=ukf --set planner.horizon=frontier_midpoint"
  "hall_obs_imu_lidar_mid_s1|$M/hallway.yaml|--seed 1 --set map=observed --set estimator=imu --set planner.horizon=frontier_midpoint"
  "hall_known_inject_s1|$M/hallway.yaml|--seed 1 --inject overrun:planning:every=7:ms=250"
  "default_s1|$M/default.yaml|--seed 1"
  "default_s2|$M/default.yaml|--seed 2"
  "uturn_obs_lidar_pred_s3|$M/u_turn.yaml|--seed 3 --set map=observed --set planner.horizon=frontier_prediction"
  "uturn_obs_stereo_mid_s5|$M/u_turn.yaml|--seed 5 --set map=observed --set sensor=stereo --set planner.horizon=frontier_midpoint"
  "zigzag_obs_lidar_mid_s1|$M/zigzag.yaml|--seed 1 --set map=observed --set planner.horizon=frontier_midpoint"
  "zigzag_obs_stereo_pred_s2|$M/zigzag.yaml|--seed 2 --set map=observed --set sensor=stereo --set planner.horizon=frontier_prediction"
  "sbend_known_s1|$M/s_bend.yaml|--seed 1"
  "straight_known_ukf_s1|$M/straight_features.yaml|--seed 1 --set estimator=ukf"
  "circuit_known_s1|$M/circuit.yaml|--seed 1"
)

usage() {
  sed -n '2,10p' "$0" >&2
  exit 2
}

fly_one() {
  local bin="$1" out="$2" spec="$3"
  local name mission extra
  IFS='|' read -r name mission extra <<<"$spec"
  # shellcheck disable=SC2086
  if ! "$bin" run "$mission" --clock lockstep --no-dds --quiet --out "$out/$name" $extra >"$out/$name.log" 2>&1; then
    echo "identity: $name failed (see $out/$name.log)" >&2
    return 1
  fi
}

# The columns of CSV file $2 named in the header of CSV file $1 (in $1's order), without the
# wall-time columns (*_ms: measured) when $3 is "drop_ms". A missing column is an error
# ("MISSING"). Fields may be quoted but hold no commas (plans.csv escapes them).
project_columns() {
  awk -F, -v ref="$1" -v drop_ms="${3:-}" '
    BEGIN { if ((getline h < ref) > 0) { n = split(h, want, ",") } }
    FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i }
    { line = ""
      for (j = 1; j <= n; j++) {
        if (drop_ms == "drop_ms" && want[j] ~ /_ms$/) continue
        line = line ((want[j] in col) ? $(col[want[j]]) : "MISSING") ","
      }
      print line }' "$2"
}

# plans.csv without the wall-time columns (solve_ms, cycle_ms, rrt_ms): those are measured.
plans_without_times() {
  project_columns "$1" "$2" drop_ms
}

# The measured values of summary.json (wall times, not the flight's behaviour).
SUMMARY_MEASURED=(solve_p50_ms solve_p99_ms cycle_p99_ms update_p50_ms update_p99_ms
                  exec_p50_us exec_p99_us exec_max_us jitter_p99_us jitter_max_us)

# JSON file $2 of both sets ($1: DIR_A, $3: DIR_B) equal as parsed values; $4...: json_compare options.
json_equal() {
  local a="$1/$2" b="$3/$2"
  shift 3
  python3 scripts/json_compare.py "$@" "$a" "$b"
}

case "${1:-}" in
  run)
    [ $# -ge 3 ] || usage
    bin="$(realpath "$2")"
    out="$3"
    jobs="${4:-2}"
    mkdir -p "$out"
    export -f fly_one
    start=$(date +%s)
    printf '%s\n' "${FLIGHTS[@]}" | xargs -d '\n' -P "$jobs" -I{} bash -c 'fly_one "$0" "$1" "$2"' "$bin" "$out" {}
    echo "identity: ${#FLIGHTS[@]} flights in $(( $(date +%s) - start )) s into $out"
    ;;
  compare)
    [ $# -eq 3 ] || usage
    a="$2"; b="$3"
    differ=0
    for spec in "${FLIGHTS[@]}"; do
      name="${spec%%|*}"
      if ! cmp -s "$a/$name/map.bt" "$b/$name/map.bt"; then
        echo "DIFFERS: $name/map.bt"
        differ=1
      fi
      if ! cmp -s <(project_columns "$a/$name/trajectory.csv" "$a/$name/trajectory.csv") \
                  <(project_columns "$a/$name/trajectory.csv" "$b/$name/trajectory.csv"); then
        echo "DIFFERS: $name/trajectory.csv"
        differ=1
      fi
      if ! json_equal "$a" "$name/events.jsonl" "$b" --lines --skip exec_ms; then
        echo "DIFFERS: $name/events.jsonl (as JSON, without exec_ms)"
        differ=1
      fi
      # run.json's world is an absolute path: it names the checkout the set was flown from.
      if ! json_equal "$a" "$name/run.json" "$b" --skip world; then
        echo "DIFFERS: $name/run.json (as JSON, without the world's absolute path)"
        differ=1
      fi
      skips=()
      for k in "${SUMMARY_MEASURED[@]}"; do skips+=(--skip "$k"); done
      if ! json_equal "$a" "$name/summary.json" "$b" "${skips[@]}"; then
        echo "DIFFERS: $name/summary.json (as JSON, without measured times)"
        differ=1
      fi
      if [ -e "$a/$name/plans.csv" ] || [ -e "$b/$name/plans.csv" ]; then
        if ! cmp -s <(plans_without_times "$a/$name/plans.csv" "$a/$name/plans.csv") \
                    <(plans_without_times "$a/$name/plans.csv" "$b/$name/plans.csv"); then
          echo "DIFFERS: $name/plans.csv (without wall times)"
          differ=1
        fi
      fi
    done
    if [ "$differ" -eq 0 ]; then
      echo "identity: all ${#FLIGHTS[@]} flights identical ($a vs $b)"
    fi
    exit "$differ"
    ;;
  *) usage ;;
esac

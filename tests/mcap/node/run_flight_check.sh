#!/usr/bin/env bash
# ctest McapNodeReader.AccountsForEveryMessageOfAFlight: flies a short lockstep flight with
# outputs and checks its flight.mcap with @mcap/core (check_flight.mjs: summary, indexes,
# schemas, message counts against trajectory.csv, plans.csv and events.jsonl); then starts a
# real-time flight, kills it with SIGKILL after KILL_AFTER_S seconds and checks that a
# streaming reader reads the chunks written before the kill. Exit 77 (SKIP) only without
# node/npm.
#
#   run_flight_check.sh AEROBAT NODE_DIR [REPO_ROOT]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
aerobat=$1
root=${3:-$(cd "$here/../../.." && pwd)}
KILL_AFTER_S=${KILL_AFTER_S:-4}

# shellcheck source=../../npm_install.sh
source "$here/../../npm_install.sh" "$2" "flight.mcap was not checked by an independent reader" @mcap/core @mcap/support
cp "$here/check_flight.mjs" "$node_dir/"

work=$(mktemp -d)
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill -9 "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
cd "$root"

echo "lockstep flight (hallway, ukf: camera frames, estimates with covariance)"
"$aerobat" run config/missions/hallway.yaml --clock lockstep --no-dds --quiet --seed 1 \
  --set estimator=ukf --out "$work/lockstep" >"$work/lockstep.log" 2>&1 || {
  cat "$work/lockstep.log"
  exit 1
}
node "$node_dir/check_flight.mjs" --run "$work/lockstep" --camera 1

echo "real-time flight killed with SIGKILL after ${KILL_AFTER_S} s"
"$aerobat" run config/missions/hallway.yaml --clock realtime --no-dds --quiet --seed 1 \
  --out "$work/killed" >"$work/killed.log" 2>&1 &
pid=$!
sleep "$KILL_AFTER_S"
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
pid=""
node "$node_dir/check_flight.mjs" --run "$work/killed" --killed 1

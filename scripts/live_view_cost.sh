#!/usr/bin/env bash
# What an attached live view costs the flight: RUNS real-time flights of the default mission
# with `aerobat foxglove` and a Foxglove client subscribed to every channel attached, and RUNS
# with `aerobat monitor` attached instead, alternating (foxglove, monitor, foxglove, ...; run i
# of both with seed i), all with the camera topic on (dds.camera: true). Prints per task the
# deadline misses of every run (summary.json) and what the client received.
#
#   scripts/live_view_cost.sh BINARY OUTDIR [RUNS]
# The client is tests/foxglove/node/subscribe_all.mjs with the pinned packages the Node test
# installed (build/release/node/foxglove; run `ctest -R FoxgloveNodeClient` once first).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "$1")
out=$2
runs=${3:-3}
node_dir=build/release/node/foxglove
domain=227
port=18765
[ -d "$node_dir/node_modules/@foxglove/ws-protocol" ] || { echo "no $node_dir: run ctest -R FoxgloveNodeClient first" >&2; exit 2; }
cp tests/foxglove/node/subscribe_all.mjs "$node_dir/"
mkdir -p "$out"

fly() {  # fly NAME SEED
  "$bin" run config/missions/default.yaml --seed "$2" --quiet --set dds.domain=$domain --set dds.camera=true \
    --out "$out/$1" >"$out/$1.log" 2>&1
}

for i in $(seq 1 "$runs"); do
  "$bin" foxglove --domain $domain --port $port >"$out/foxglove_$i.bridge.log" 2>&1 &
  bridge=$!
  node "$node_dir/subscribe_all.mjs" "ws://127.0.0.1:$port" >"$out/foxglove_$i.client.json" &
  client=$!
  sleep 2
  fly "foxglove_$i" "$i"
  sleep 1
  kill -TERM $client; wait $client || true
  kill -TERM $bridge; wait $bridge || true

  "$bin" monitor --domain $domain --json --duration 600 >"$out/monitor_$i.monitor.jsonl" 2>&1 &
  mon=$!
  sleep 2
  fly "monitor_$i" "$i"
  sleep 1
  kill -TERM $mon; wait $mon || true
done

python3 - "$out" "$runs" <<'PY'
import json, sys
out, runs = sys.argv[1], int(sys.argv[2])
tasks = ["sim", "estimation", "mapping", "planning", "control", "telemetry", "monitor"]
print("| run | outcome | " + " | ".join(tasks) + " | total |")
print("|---|---|" + "---|" * (len(tasks) + 1))
for tool in ["foxglove", "monitor"]:
    for i in range(1, runs + 1):
        s = json.load(open(f"{out}/{tool}_{i}/summary.json"))
        m = [s["tasks"][t]["deadline_misses"] for t in tasks]
        print(f"| {tool} {i} | {s['outcome']} | " + " | ".join(map(str, m)) + f" | {sum(m)} |")
for i in range(1, runs + 1):
    c = json.load(open(f"{out}/foxglove_{i}.client.json"))
    total = sum(v["messages"] for v in c.values())
    mb = sum(v["bytes"] for v in c.values()) / 1e6
    print(f"client {i}: {total} messages, {mb:.1f} MB;",
          ", ".join(f"{k} {v['messages']}" for k, v in sorted(c.items())))
PY

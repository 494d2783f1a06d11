#!/usr/bin/env bash
# DDS publish -> `aerobat monitor` receive latency on the state topic (aerobat/state/truth:
# receive time - t_publish, both CLOCK_MONOTONIC of this host) during a realtime run of the
# hallway mission, next to `ddsperf -L ping pong` on the same loopback configuration as the
# baseline (Cyclone's own round-trip/2 for 12-byte samples). Everything stays on `lo`, in a
# domain of its own (AEROBAT_DDS_BENCH_DOMAIN, default 199).
# Usage: dds_latency.sh BUILD_DIR OUT_DIR   (run by `make bench`).
set -euo pipefail
build=${1:-build/release}
out=${2:-$build/bench-results}
mkdir -p "$out"
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
exe="$build/apps/aerobat"
domain=${AEROBAT_DDS_BENCH_DOMAIN:-199}
secs=${AEROBAT_DDS_BENCH_SECONDS:-10}
[ -x "$exe" ] || { echo "dds_latency: $exe not built" >&2; exit 1; }

# --- aerobat: run + monitor -------------------------------------------------------------
"$exe" monitor --domain "$domain" --json --duration $((secs + 30)) >"$out/dds_monitor.jsonl" 2>"$out/dds_monitor.err" &
mon=$!
sleep 1
"$exe" run "$src/config/missions/hallway.yaml" --clock realtime --quiet --set time_limit_s="$secs" \
  --set dds.domain="$domain" --out "$out/dds_run" >"$out/dds_run.log" 2>&1 || true
sleep 1.5
kill -INT "$mon" 2>/dev/null || true
wait "$mon" || true
summary=$(tail -n 1 "$out/dds_monitor.jsonl")
field() {  # $1 topic, $2 key -> number
  python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print(d["topics"][sys.argv[2]][sys.argv[3]])' "$summary" "$1" "$2"
}
t=aerobat/state/truth
echo "aerobat $t publish->receive: p50 $(field $t latency_p50_us) us  p99 $(field $t latency_p99_us) us  max $(field $t latency_max_us) us  ($(field $t received) samples, $(field $t rate_hz) Hz, dropped $(field $t dropped))"

# --- baseline: ddsperf ping/pong on the same loopback configuration -----------------------
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces></General></Domain></CycloneDDS>'
if command -v ddsperf >/dev/null; then
  timeout $((secs + 10)) ddsperf -D $((secs + 4)) -i "$domain" pong >"$out/ddsperf_pong.txt" 2>&1 &
  pong=$!
  sleep 1
  timeout $((secs + 10)) ddsperf -D "$secs" -i "$domain" -L ping >"$out/ddsperf_ping.txt" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  # The last report line for the remote pong (not the ping process's own "self" line).
  line=$(grep -E " size 12 mean" "$out/ddsperf_ping.txt" | grep -v "$(grep -oE 'participant [^ ]+: new \(self\)' "$out/ddsperf_ping.txt" | awk '{print $2}' | tr -d ':')" | tail -n 1 || true)
  echo "ddsperf -L ping pong (round trip, 12 B): ${line:-no result, see $out/ddsperf_ping.txt}"
else
  echo "ddsperf not installed (cyclonedds-tools)" >&2
fi
{
  echo "{\"aerobat_state_truth\": $(python3 -c 'import json,sys; print(json.dumps(json.loads(sys.argv[1])["topics"]["aerobat/state/truth"]))' "$summary"),"
  echo " \"ddsperf_ping_pong\": \"${line:-}\"}"
} >"$out/dds_latency.json"

#!/usr/bin/env bash
# DDS publish -> `aerobat monitor` receive latency on the state topic (aerobat/state/truth:
# receive time - t_publish, both CLOCK_MONOTONIC of this host) during a realtime run of the
# hallway mission, next to `ddsperf -L ping pong` on the same loopback configuration (Cyclone's
# own round trip for 12-byte samples), run twice: beside a flight like the monitor's (same CPU
# load, the flight with --no-dds) and on the machine without a flight. Everything stays on
# `lo`, in domains of its own (AEROBAT_DDS_BENCH_DOMAIN, default 199, and the next two).
#
# The monitor runs as a normal (SCHED_OTHER) process, as a user would start it, and -- where
# SCHED_FIFO is permitted -- once more under `chrt -f 20` (below every flight task). Its
# --trace file says when the slow samples were published: the share that falls within 5 ms
# after a planning release (run time a multiple of 200 ms) or a map publication (of 1 s) is
# printed (docs/realtime.md, latency: IMU to command, and over DDS).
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
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces></General></Domain></CycloneDDS>'

# --- aerobat: run + monitor, optionally under a command prefix (chrt) ----------------------
# monitor_run TAG DOMAIN [PREFIX...]: prints one line; leaves $out/dds_monitor_TAG.jsonl.
monitor_run() {
  local tag=$1 dom=$2
  shift 2
  "$@" "$exe" monitor --domain "$dom" --json --duration $((secs + 30)) --trace "$out/dds_trace_$tag.csv" \
    >"$out/dds_monitor_$tag.jsonl" 2>"$out/dds_monitor_$tag.err" &
  local mon=$!
  sleep 1
  "$exe" run "$src/config/missions/hallway.yaml" --clock realtime --quiet --set time_limit_s="$secs" \
    --set dds.domain="$dom" --out "$out/dds_run_$tag" >"$out/dds_run_$tag.log" 2>&1 || true
  sleep 1.5
  kill -INT "$mon" 2>/dev/null || true
  wait "$mon" || true
  python3 - "$out/dds_monitor_$tag.jsonl" "$out/dds_trace_$tag.csv" "$tag" <<'EOF'
import csv, json, sys
summary = json.loads(open(sys.argv[1]).read().splitlines()[-1])
t = summary["topics"]["aerobat/state/truth"]
rows = [r for r in csv.DictReader(open(sys.argv[2])) if r["topic"] == "aerobat/state/truth"]
# The run's epoch: the first truth sample is taken at run time 0 (t_sample = epoch + run time).
epoch = min(int(r["t_sample_ns"]) for r in rows) if rows else 0
slow = [int(r["t_publish_ns"]) - epoch for r in rows if int(r["t_receive_ns"]) - int(r["t_publish_ns"]) > 1_000_000]
near = lambda dt, period: dt % period < 5_000_000
at_plan = sum(near(dt, 200_000_000) for dt in slow)
at_map = sum(near(dt, 1_000_000_000) for dt in slow)
print(f"aerobat monitor ({sys.argv[3]}) aerobat/state/truth publish->receive: p50 {t['latency_p50_us']:.0f} us  "
      f"p99 {t['latency_p99_us']:.0f} us  max {t['latency_max_us']:.0f} us  ({t['received']} samples, "
      f"{t['rate_hz']:.1f} Hz, dropped {t['dropped']}); > 1 ms: {len(slow)}, of them {at_plan} within 5 ms "
      f"after a planning release ({at_map} after a map publication)")
EOF
}
monitor_run normal "$domain"
if chrt -f 20 true 2>/dev/null; then
  monitor_run fifo20 $((domain + 1)) chrt -f 20
else
  echo "chrt -f 20 not permitted here: no SCHED_FIFO monitor run"
fi

# --- baseline: ddsperf ping/pong on the same loopback configuration -----------------------
# ddsperf_run TAG DOMAIN: one ping/pong pair for $secs; prints the last report line of the
# remote pong (not the ping process's own "self" line).
ddsperf_run() {
  local tag=$1 dom=$2 line
  timeout $((secs + 10)) ddsperf -D $((secs + 4)) -i "$dom" pong >"$out/ddsperf_pong_$tag.txt" 2>&1 &
  local pong=$!
  sleep 1
  timeout $((secs + 10)) ddsperf -D "$secs" -i "$dom" -L ping >"$out/ddsperf_ping_$tag.txt" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  local self
  self=$(grep -oE 'participant [^ ]+: new \(self\)' "$out/ddsperf_ping_$tag.txt" | awk '{print $2}' | tr -d ':' || true)
  line=$(grep -E " size 12 mean" "$out/ddsperf_ping_$tag.txt" | grep -v "${self:-no-self-line}" || true)
  # ddsperf reports once a second; the whole run's worst round trip is the largest "max".
  worst=$(echo "$line" | grep -oE 'max [0-9.]+us' | awk '{v=$2+0; if (v>m) m=v} END {if (NR) printf "%.0f us", m}')
  echo "ddsperf -L ping pong ($tag, round trip, 12 B): last second: $(echo "$line" | tail -n 1 | sed 's/^.*size 12 //')" \
    "; worst over the run: ${worst:-no result, see $out/ddsperf_ping_$tag.txt}"
}
if command -v ddsperf >/dev/null; then
  # Beside a flight: the same mission and duration, without DDS, so only its CPU load is shared.
  "$exe" run "$src/config/missions/hallway.yaml" --clock realtime --quiet --no-dds --set time_limit_s=$((secs + 2)) \
    --out "$out/dds_run_ddsperf" >"$out/dds_run_ddsperf.log" 2>&1 &
  flight=$!
  ddsperf_run flight $((domain + 2))
  wait "$flight" || true
  ddsperf_run idle $((domain + 2))
else
  echo "ddsperf not installed (cyclonedds-tools)" >&2
fi
python3 - "$out" <<'EOF' >"$out/dds_latency.json"
import json, os, sys
out = sys.argv[1]
res = {}
for tag in ("normal", "fifo20"):
    p = os.path.join(out, f"dds_monitor_{tag}.jsonl")
    if os.path.exists(p) and os.path.getsize(p) > 0:
        res[f"aerobat_state_truth_{tag}"] = json.loads(open(p).read().splitlines()[-1])["topics"]["aerobat/state/truth"]
print(json.dumps(res))
EOF

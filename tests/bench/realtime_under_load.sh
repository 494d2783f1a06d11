#!/usr/bin/env bash
# The default mission (the whole stack) flown in real time beside two busy-looping processes of
# normal priority (SCHED_OTHER, nice 0), one per core of a 2-core machine: the stack's tasks run
# SCHED_FIFO where permitted, so the load should cost them nothing. Reports each task's
# deadline misses (summary.json), the outcome and what real-time set-up the run got (#20 part 6;
# README, Real time under load).
#
# Usage: realtime_under_load.sh BUILD_DIR OUT_DIR [SEED]   (run by `make bench`)
# LOAD_PROCS (default 2) busy loops; REALTIME_LOAD_SEED (default 1) when SEED is not given.
set -euo pipefail
build=${1:-build/release}
out=${2:-$build/bench-results}
seed=${3:-${REALTIME_LOAD_SEED:-1}}
procs=${LOAD_PROCS:-2}
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
exe="$build/apps/aerobat"
[ -x "$exe" ] || { echo "realtime_under_load: $exe not built" >&2; exit 1; }
run_dir="$out/realtime_under_load"
rm -rf "$run_dir"
mkdir -p "$out"

# The busy loops: plain shell processes at the default priority, killed by pid when we leave.
loads=()
stop_loads() {
  for pid in "${loads[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${loads[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop_loads EXIT
for _ in $(seq "$procs"); do
  bash -c 'while :; do :; done' &
  loads+=("$!")
done
sleep 1  # the loops are spinning before the flight starts

"$exe" run "$src/config/missions/default.yaml" --clock realtime --no-dds --quiet --seed "$seed" \
  --out "$run_dir" >"$out/realtime_under_load.log" 2>&1 || true
stop_loads
trap - EXIT

python3 - "$run_dir/summary.json" "$procs" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
tasks = s["tasks"]
misses = ", ".join(f"{n} {t['deadline_misses']}/{t['cycles']}" for n, t in tasks.items())
overruns = sum(t.get("overruns", 0) for t in tasks.values())
setup = "; ".join(s.get("setup", []))
print(f"realtime_under_load (default mission, seed {sys.argv[3]}, beside {sys.argv[2]} busy loops): "
      f"{s['outcome']} after {s['flight_time_s']:.1f} s; deadline misses/cycles: {misses}; overruns {overruns}")
print(f"  set-up: {setup}")
PY

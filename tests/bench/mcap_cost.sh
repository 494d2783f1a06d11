#!/usr/bin/env bash
# What writing flight.mcap costs (#21): the default mission flown with flight_log.mcap true and
# false in alternating pairs, the same seed, so machine load meets both alike.
#   - lockstep: user CPU seconds of the whole run (/usr/bin/time), PAIRS pairs, seed 1;
#   - real time: each real-time task's deadline misses (summary.json), seeds 1..PAIRS.
# Prints a table of each; run by `make bench` or by hand:
#
#   tests/bench/mcap_cost.sh BUILD_DIR OUT_DIR      (PAIRS=3 by default; REALTIME=0 skips real time)
set -euo pipefail
build=${1:-build/release}
out=${2:-$build/bench-results}/mcap_cost
pairs=${PAIRS:-3}
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../.."
exe="$build/apps/aerobat"
[ -x "$exe" ] || { echo "mcap_cost: $exe not built" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
fly() {  # fly CLOCK MCAP SEED DIR
  "$exe" run config/missions/default.yaml --clock "$1" --no-dds --quiet --seed "$3" --out "$4" \
    --set flight_log.mcap="$2" >"$4.log" 2>&1
}
echo "| pair | lockstep user CPU s, flight.mcap on | off |"
echo "|---|---|---|"
for i in $(seq "$pairs"); do
  for m in true false; do
    /usr/bin/time -f "%U" -o "$out/cpu_${m}_$i" "$exe" run config/missions/default.yaml --clock lockstep \
      --no-dds --quiet --seed 1 --out "$out/lockstep_${m}_$i" --set flight_log.mcap="$m" >/dev/null 2>&1
  done
  echo "| $i | $(cat "$out/cpu_true_$i") | $(cat "$out/cpu_false_$i") |"
done
[ "${REALTIME:-1}" = "0" ] && exit 0
echo
echo "| seed | real-time misses (sim, estimation, mapping, planning, control), flight.mcap on | off |"
echo "|---|---|---|"
misses() {
  python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['tasks']; print(' '.join(str(t[k]['deadline_misses']) for k in ('sim','estimation','mapping','planning','control')))" "$1/summary.json"
}
for s in $(seq "$pairs"); do
  for m in true false; do fly realtime $m "$s" "$out/realtime_${m}_$s"; done
  echo "| $s | $(misses "$out/realtime_true_$s") | $(misses "$out/realtime_false_$s") |"
done

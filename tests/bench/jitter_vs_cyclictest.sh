#!/usr/bin/env bash
# Release jitter of aerobat's RealtimeExecutor next to cyclictest's wake-up latency, same
# periods (1 ms and 10 ms), same duration (10 s; AEROBAT_JITTER_SECONDS overrides), same
# policy: SCHED_FIFO 80 for both when this user may (chrt -f 80 works), the default policy
# for both otherwise. Both figures are "woke up at - scheduled release".
# Usage: jitter_vs_cyclictest.sh BUILD_DIR OUT_DIR   (run by `make bench` after the binaries;
# reuses OUT_DIR/bench_executor_jitter.json when that run produced it).
set -euo pipefail
build=${1:-build/release}
out=${2:-$build/bench-results}
mkdir -p "$out"
secs=${AEROBAT_JITTER_SECONDS:-10}
bin="$build/tests/bench/bench_executor_jitter"
json="$out/bench_executor_jitter.json"

if chrt -f 80 true 2>/dev/null; then prio=80; policy="SCHED_FIFO 80"; else prio=0; policy="default"; fi

# --- ours --------------------------------------------------------------------------------
if [ ! -s "$json" ]; then
  [ -x "$bin" ] || { echo "jitter_vs_cyclictest: $bin not built" >&2; exit 1; }
  AEROBAT_JITTER_SECONDS=$secs AEROBAT_JITTER_PRIORITY=$prio \
    "$bin" --benchmark_out="$json" --benchmark_out_format=json >"$out/bench_executor_jitter.log" 2>&1
fi
# One line per period: period_us p50 p99 max cycles fifo
ours=$(awk '
  /"name": "BM_ExecutorJitter\/period_us:/ { match($0, /period_us:[0-9]+/); p = substr($0, RSTART + 10, RLENGTH - 10) }
  p != "" && /"(p50_us|p99_us|max_us|cycles|fifo)":/ { key = $1; gsub(/[":]/, "", key); val = $2; gsub(/,/, "", val); v[key] = val + 0 }
  p != "" && /^ *}/ { print p, v["p50_us"], v["p99_us"], v["max_us"], v["cycles"], v["fifo"]; p = "" }
  ' "$json")

# --- cyclictest ----------------------------------------------------------------------------
command -v cyclictest >/dev/null || { echo "jitter_vs_cyclictest: cyclictest not installed (rt-tests)" >&2; exit 1; }
ct_flags=(-m -q -D "$secs" -h 10000)
# -n (clock_nanosleep) was removed in rt-tests 2.x, where it is the default.
# (cyclictest exits 0 even on a bad option, so look at what it says.)
probe=$(cyclictest -n -q -l 1 -i 1000 2>&1 || true)
if [[ $probe != *"invalid option"* ]]; then ct_flags+=(-n); fi
if [ "$prio" -gt 0 ]; then ct_flags+=(-p "$prio"); fi
cyclic() {  # $1 = interval us -> "p50 p99 max cycles" (p50/p99 from the 1-us histogram)
  local file="$out/cyclictest_${1}us.txt"
  cyclictest "${ct_flags[@]}" -i "$1" >"$file" 2>&1
  awk '
    /^[0-9]+ [0-9]+$/ { n[$1 + 0] = $2 + 0; total += $2; if ($1 + 0 > top) top = $1 + 0 }
    /^# Histogram Overflows:/ { over = $4 + 0 }
    /^# Max Latencies:/ { max = $4 + 0 }
    END {
      all = total + over; r50 = all * 0.50; r99 = all * 0.99; acc = 0; p50 = ">" top; p99 = ">" top
      for (i = 0; i <= top; i++) { acc += n[i]; if (acc >= r50 && p50 ~ />/) p50 = i; if (acc >= r99 && p99 ~ />/) p99 = i }
      print p50, p99, max, all
    }' "$file"
}

printf '\nRelease jitter, %s s per run, policy %s (cyclictest %s)\n' "$secs" "$policy" "${ct_flags[*]}"
printf '%-10s %-22s %-14s %10s %10s %10s %8s\n' period tool policy p50_us p99_us max_us cycles
for period in 10000 1000; do
  line=$(echo "$ours" | awk -v p="$period" '$1 == p')
  if [ -n "$line" ]; then
    read -r _ p50 p99 max cycles fifo <<<"$line"
    pol=$([ "$fifo" = 1 ] && echo "SCHED_FIFO" || echo "default")
    printf '%-10s %-22s %-14s %10.1f %10.1f %10.1f %8d\n' "${period}us" "aerobat RealtimeExec" "$pol" "$p50" "$p99" "$max" "$cycles"
  fi
  read -r cp50 cp99 cmax ccycles <<<"$(cyclic "$period")"
  printf '%-10s %-22s %-14s %10s %10s %10s %8s\n' "${period}us" "cyclictest" "$policy" "$cp50" "$cp99" "$cmax" "$ccycles"
done
echo "(cyclictest reports whole microseconds; raw output in $out/cyclictest_*us.txt)"

#!/usr/bin/env bash
# Runs the fuzz targets of a `fuzz` preset build one after the other (`make fuzz`), each for
# SECONDS, niced, one process (no -jobs/-workers: the machine is shared). Each starts from its
# seeds (tests/fuzz/corpus/<t>/) and regression inputs (tests/fuzz/regressions/<t>/); inputs it
# finds new go to BUILD/corpus/<t>/ (not the source tree), a crashing input to
# BUILD/artifacts/<t>/, the log to BUILD/fuzz-<t>.log. Prints executions per target and exits
# 1 when any target crashed, leaked, hit a sanitizer, timed out or overran its memory limit.
#
#   bash tests/fuzz/run_fuzzers.sh [BUILD=build/fuzz] [SECONDS=60]     (FUZZ_TARGETS="cli world" picks)
set -uo pipefail

# Absolute: the mission target works in its own scratch folder (its current directory).
BUILD=$(realpath -m "${1:-build/fuzz}")
SECONDS_EACH=${2:-60}
TARGETS=${FUZZ_TARGETS:-cli mission world dds_sample}
SRC=$(cd "$(dirname "$0")" && pwd)

declare -A MAX_LEN=([cli]=4096 [mission]=8192 [world]=16384 [dds_sample]=4096)
declare -A DICT=([cli]=cli.dict [mission]=mission.dict [world]=mission.dict)

export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
summary=()
for t in $TARGETS; do
  bin=$BUILD/tests/fuzz/${t}_fuzz
  if [ ! -x "$bin" ]; then
    echo "run_fuzzers: $bin not built (cmake --build --preset fuzz)" >&2
    exit 2
  fi
  work=$BUILD/corpus/$t
  artifacts=$BUILD/artifacts/$t/
  log=$BUILD/fuzz-$t.log
  mkdir -p "$work" "$artifacts"
  args=(-max_total_time="$SECONDS_EACH" -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=1024
        -max_len="${MAX_LEN[$t]:-4096}" -print_final_stats=1 -artifact_prefix="$artifacts")
  if [ -n "${DICT[$t]:-}" ]; then args+=(-dict="$SRC/${DICT[$t]}"); fi
  dirs=("$work" "$SRC/corpus/$t")
  if [ -d "$SRC/regressions/$t" ]; then dirs+=("$SRC/regressions/$t"); fi
  echo "fuzzing $t for ${SECONDS_EACH} s (log $log)"
  nice -n 19 "$bin" "${args[@]}" "${dirs[@]}" >"$log" 2>&1
  rc=$?
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log" | tail -1)
  rate=$(awk '/stat::average_exec_per_sec/ {print $2}' "$log" | tail -1)
  corpus=$(find "$work" -type f | wc -l)
  if [ "$rc" -eq 0 ]; then
    result="ok"
  else
    result="FAILED (exit $rc; see $log and $artifacts)"
    failed+=("$t")
    grep -E "ERROR: |SUMMARY: |==[0-9]+==|runtime error|deadly signal|Test unit written" "$log" | head -20 >&2
  fi
  summary+=("$(printf '%-11s %8s s %12s execs %8s exec/s %6s new inputs  %s' "$t" "$SECONDS_EACH" "${execs:-?}" \
    "${rate:-?}" "$corpus" "$result")")
done

echo
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "run_fuzzers: findings in: ${failed[*]}" >&2
  exit 1
fi

#!/usr/bin/env bash
# `make bench`: run every benchmark binary, then every extra benchmark script in tests/bench/
# (e.g. jitter next to cyclictest). JSON results go to BUILD/bench-results/.
set -euo pipefail
build=${1:-build/release}
here=$(cd "$(dirname "$0")" && pwd)
out="$build/bench-results"
mkdir -p "$out"
shopt -s nullglob
for bin in "$build"/tests/bench/bench_*; do
  [ -x "$bin" ] || continue
  name=$(basename "$bin")
  echo "== $name"
  "$bin" --benchmark_out="$out/$name.json" --benchmark_out_format=json --benchmark_counters_tabular=true
done
for script in "$here"/*.sh; do
  [ "$(basename "$script")" = "run_benchmarks.sh" ] && continue
  echo "== $(basename "$script")"
  bash "$script" "$build" "$out"
done
echo "results in $out"

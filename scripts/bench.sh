#!/usr/bin/env bash
# Runs every Google Benchmark binary in build/release/bench, writes one JSON per binary, prints
# a compact table (name, CPU time) and flags benchmarks > 20% slower than bench/baseline.json.
# Never fails on a slowdown (benchmark noise must not fail CI): exit 0 unless a binary crashes.
#
#   scripts/bench.sh [OUT_DIR] [-- extra benchmark args]     (default OUT_DIR: results/bench)
#   VANTAGE_BENCH_CPU=1 scripts/bench.sh    # pin to one core with taskset (as the baseline was)
#   VANTAGE_BENCH_BASELINE=path scripts/bench.sh             # another baseline
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/bench}
shift || true
[ "${1:-}" = "--" ] && shift
bench_dir=build/release/bench
baseline=${VANTAGE_BENCH_BASELINE:-bench/baseline.json}
mapfile -t bins < <(find "$bench_dir" -type f -name 'vantage_*_bench' -perm -u+x 2>/dev/null | sort)
if [ ${#bins[@]} -eq 0 ]; then
  echo "bench.sh: no benchmark binaries in $bench_dir (run scripts/build.sh release)" >&2
  exit 1
fi
pin=()
if [ -n "${VANTAGE_BENCH_CPU:-}" ] && command -v taskset >/dev/null; then pin=(taskset -c "$VANTAGE_BENCH_CPU"); fi
mkdir -p "$out"
start=$(date +%s)
for b in "${bins[@]}"; do
  name=$(basename "$b")
  echo "== $name" >&2
  "${pin[@]}" "$b" --benchmark_format=json --benchmark_out_format=json \
    --benchmark_out="$out/$name.json" "$@" >/dev/null
done
echo "benchmarks took $(( $(date +%s) - start )) s; JSON in $out" >&2
/usr/bin/python3 scripts/bench_compare.py --baseline "$baseline" "$out"/*.json

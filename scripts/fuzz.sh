#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang++ with -fsanitize=fuzzer,address,undefined)
# in build/fuzz and runs each for SECONDS (default 60).
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 20 tum config
# Targets: tum kitti euroc base_tum point_csv point_ply config. Seeds: tests/fuzz/corpus/<t>
# (small, committed); the growing corpus lives in build/fuzz/corpus/<t>, crashes go to
# build/fuzz/crashes/<t>/. Exit 1 if any target found a crash, leak or timeout; then add the
# input as a regression test (tests/fuzz/regressions/<t>/, replayed by scripts/run_tests.sh
# via `scripts/fuzz.sh replay`) and fix the reader.
#   scripts/fuzz.sh replay                     runs every target once on its regression inputs
set -euo pipefail
cd "$(dirname "$0")/.."
ALL_TARGETS=(tum kitti euroc base_tum point_csv point_ply config)
mode=run
seconds=60
if [ "${1:-}" = "replay" ]; then mode=replay; shift; elif [ -n "${1:-}" ]; then seconds=$1; shift; fi
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${ALL_TARGETS[@]}")

CXX_FUZZ=${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14 || true)}
if [ -z "$CXX_FUZZ" ]; then echo "fuzz: clang++ not found (scripts/setup.sh installs it)" >&2; exit 1; fi
args=()
if command -v ccache >/dev/null 2>&1; then args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S tests/fuzz -B build/fuzz -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=None \
  "${args[@]}" >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build build/fuzz -j "${VANTAGE_JOBS:-$(nproc)}" --target "${build_targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
for t in "${targets[@]}"; do
  bin=build/fuzz/fuzz_$t
  if [ "$mode" = replay ]; then
    dir=tests/fuzz/regressions/$t
    inputs=()
    [ -d "$dir" ] && mapfile -t inputs < <(find "$dir" -type f | sort)
    inputs+=(tests/fuzz/corpus/"$t"/*)
    if "$bin" "${inputs[@]}" >"build/fuzz/replay_$t.log" 2>&1; then
      echo "fuzz replay $t: ${#inputs[@]} inputs OK"
    else
      echo "fuzz replay $t: FAILED (build/fuzz/replay_$t.log)"; tail -30 "build/fuzz/replay_$t.log"
      failed+=("$t")
    fi
    continue
  fi
  corpus=build/fuzz/corpus/$t
  crashes=build/fuzz/crashes/$t
  mkdir -p "$corpus" "$crashes"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  log=build/fuzz/$t.log
  if "$bin" "$corpus" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 >"$log" 2>&1; then
    runs=$(grep -o 'Done [0-9]* runs' "$log" | grep -o '[0-9]*' || echo "?")
    echo "fuzz $t: ${seconds}s, ${runs} executions, no crash (corpus $(ls "$corpus" | wc -l) inputs)"
  else
    echo "fuzz $t: CRASH — see $log and $crashes/"; grep -m5 -E 'ERROR|SUMMARY|runtime error' "$log" || true
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then echo "fuzz: failures in ${failed[*]}" >&2; exit 1; fi

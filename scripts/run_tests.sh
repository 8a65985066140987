#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite — the Release build through
# ctest, clang-tidy over the library sources (scripts/tidy.sh), then an ASan+UBSan build of the
# tests through ctest, a short libFuzzer pass over the
# readers and the config loader (scripts/fuzz.sh, VANTAGE_FUZZ_SECONDS per target, default 10),
# a ThreadSanitizer build of the sweep tests (build/tsan, that target only)
# and the Slurm / GNU parallel check (scripts/test_slurm.sh; SKIPPED where Slurm cannot
# start). CI runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each stage's wall time, so that the time CI takes can be read off its log.
stage_start=$SECONDS
stage() {
  echo "   (previous stage: $((SECONDS - stage_start)) s; total $SECONDS s)"
  stage_start=$SECONDS
  echo "== $1 =="
}
stage "Set-up (scripts/setup.sh)"
scripts/setup.sh
jobs=${VANTAGE_JOBS:-$(nproc)}

stage "Release build and tests"
scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j "$jobs"

stage "clang-tidy: bugprone-*, performance-*, readability-function-size (.clang-tidy)"
scripts/tidy.sh build/release

stage "ASan + UBSan build and tests"
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j "$jobs"

stage "ThreadSanitizer: the sweep machinery (worker threads, concurrent record writes)"
tsan_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
           -DVANTAGE_TSAN=ON -DVANTAGE_BUILD_BENCHMARKS=OFF)
if command -v ccache >/dev/null 2>&1; then tsan_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build/tsan "${tsan_args[@]}" >/dev/null
cmake --build build/tsan -j "$jobs" --target vantage_sweep_tests
TSAN_OPTIONS=halt_on_error=1 build/tsan/tests/runner/vantage_sweep_tests --gtest_brief=1

stage "libFuzzer: regression inputs, then a short pass per target"
scripts/fuzz.sh replay
scripts/fuzz.sh "${VANTAGE_FUZZ_SECONDS:-10}"

stage "Slurm job array and GNU parallel against a local sweep"
scripts/test_slurm.sh
echo "   (last stage: $((SECONDS - stage_start)) s; total $SECONDS s)"

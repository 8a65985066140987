#!/usr/bin/env bash
# Configures and builds one build directory.
#   scripts/build.sh release   -> build/release (Release)
#   scripts/build.sh asan      -> build/asan    (ASan + UBSan, tests only)
# Extra arguments are passed to cmake's configure step. Set VANTAGE_WERROR=1 for -Werror
# (CI does).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
shift || true
jobs=${VANTAGE_JOBS:-$(nproc)}
werror=OFF
if [ "${VANTAGE_WERROR:-0}" = "1" ] || [ "${CI:-}" = "true" ]; then werror=ON; fi

case "$kind" in
  release) args=(-DCMAKE_BUILD_TYPE=Release) ;;
  # -O1 -g1 (line tables): what ASan's reports need, at about 55 % of the compile time of
  # RelWithDebInfo's -O2 -g (measured on rgbd_slam.cpp, horizon_test.cpp, ceres_trust_region.cpp).
  asan) args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
              -DVANTAGE_SANITIZE=ON -DVANTAGE_BUILD_BENCHMARKS=OFF) ;;
  *) echo "build.sh: unknown build kind '$kind' (release|asan)" >&2; exit 2 ;;
esac

# ccache, where installed, makes rebuilds in other worktrees/build dirs cheap (not required).
if command -v ccache >/dev/null 2>&1; then args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

cmake -S . -B "build/$kind" "${args[@]}" -DVANTAGE_WARNINGS_AS_ERRORS=$werror "$@" >/dev/null
cmake --build "build/$kind" -j "$jobs"

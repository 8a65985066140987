#!/usr/bin/env bash
# clang-tidy (.clang-tidy at the root) over the library and tool sources of a configured build:
#   scripts/tidy.sh [BUILD_DIR]      default build/release (needs its compile_commands.json)
# Every finding is an error (exit 1). Tests are not checked (gtest macros trip bugprone-*).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
tidy=$(command -v clang-tidy || command -v clang-tidy-14 || true)
runner=$(command -v run-clang-tidy || command -v run-clang-tidy-14 || true)
if [ -z "$tidy" ] || [ -z "$runner" ]; then
  echo "tidy: clang-tidy not found (scripts/setup.sh installs it)" >&2
  exit 1
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy: $build/compile_commands.json missing: configure $build first (scripts/build.sh)" >&2
  exit 1
fi
# Generated sources (embedded configs) live in the build tree and are not checked.
"$runner" -clang-tidy-binary "$tidy" -p "$build" -j "${VANTAGE_JOBS:-$(nproc)}" -quiet \
  "$PWD/(core|solvers|experiments)/(src|cli)/.*\.cpp$" \
  >"$build/tidy.log" 2>&1 || {
  grep -E "(warning|error):" "$build/tidy.log" | sort -u | head -50 >&2
  echo "tidy: findings above (full log: $build/tidy.log)" >&2
  exit 1
}
echo "tidy: no findings ($(grep -c '"file"' "$build/compile_commands.json") compile commands)"

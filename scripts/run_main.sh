#!/usr/bin/env bash
# README command 1: set up, build, and run the main job with its embedded default config.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
exec build/release/experiments/vantage run --jobs "$(nproc)" "$@"

#!/usr/bin/env bash
# Runs a vantage sweep as a Slurm job array: each array task runs one deterministic shard.
#
#   sbatch --array=0-15 scripts/slurm_sweep.sbatch configs/sweeps/solver_degree.yaml results/ablation
#
# Every task writes its records into the same folder (one file per run, written atomically),
# so tasks never conflict; re-submitting the array after a failure re-runs only unfinished
# runs. When all tasks are done:
#
#   build/release/experiments/vantage table results/ablation --layout ablation
#
# The same shards run under GNU parallel on one machine:
#   parallel -j 4 build/release/experiments/vantage sweep SWEEP.yaml --shard {}/16 --out DIR ::: $(seq 0 15)
#SBATCH --job-name=vantage-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

sweep=${1:?usage: sbatch --array=0-N slurm_sweep.sbatch SWEEP.yaml OUT_DIR}
out=${2:?usage: sbatch --array=0-N slurm_sweep.sbatch SWEEP.yaml OUT_DIR}
vantage=${VANTAGE_BIN:-build/release/experiments/vantage}
: "${SLURM_ARRAY_TASK_ID:?not running inside a Slurm job array}"
: "${SLURM_ARRAY_TASK_COUNT:?not running inside a Slurm job array}"

exec "$vantage" sweep "$sweep" --jobs 1 --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --out "$out"

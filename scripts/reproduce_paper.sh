#!/usr/bin/env bash
# One command for the paper's Sec. V: builds (Release), runs every experiment, renders every
# table (Markdown + LaTeX) and figure (the notebooks) into results/, and writes
# results/REPORT.md (our numbers beside the paper's, a verdict per claim, generated from the data
# by scripts/make_report.py). Resumable: finished runs are skipped when re-run.
#
#   scripts/reproduce_paper.sh [--jobs N] [--out DIR] [--sim2-seeds N] [--sim1-seeds N]
#                              [--mapping-seeds N] [--ablation-seeds N] [--variants-seeds N]
#                              [--skip-build]
#                              [--set key=value]...   (passed to every run, e.g. a smoke test:
#                                                      --set experiment.max_time=3)
#                              [--parts LIST]         (comma-separated subset of the experiments
#                                                      sim2,sim1,mapping,mapping_variants,ablation,
#                                                      variants,regression,
#                                                      worlds,map_layers,bench,frames,sensing;
#                                                      default all;
#                                                      tables, figures and the report always run;
#                                                      optional, not in the default:
#                                                      variants_axes, ~1 h: the paper preset's
#                                                      θ_max × λ_d sweep of issue 15)
#
# Repeat counts (defaults): 5 seeds everywhere — per planner in Sim2, per planner and offset in
# Sim1, per layer in the mapping evaluation, per solver x degree in the ablation. Five is the only
# count the paper states ("after repeating the simulation five times", Sec. V-B); it gives each
# CI four degrees of freedom. The whole command took 38 min on the shared 2-core machine (load
# 5-8; issue 12's sensing costs 8-10 s of CPU per simulated minute) before the feature model's
# calibration, which costs more per frame (docs/reproduction.md); --parts runs a subset.
# VANTAGE_BIN=path uses another vantage binary (with --skip-build).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
sets=()
jobs=2 out=results sim2_seeds=5 sim1_seeds=5 mapping_seeds=5 ablation_seeds=5 variants_seeds=5 build=1
all_parts=sim2,sim1,mapping,mapping_variants,ablation,variants,regression,worlds,map_layers,bench,frames,sensing
parts=$all_parts
optional_parts=variants_axes
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --sim2-seeds) sim2_seeds=$2; shift 2 ;;
    --sim1-seeds) sim1_seeds=$2; shift 2 ;;
    --mapping-seeds) mapping_seeds=$2; shift 2 ;;
    --ablation-seeds) ablation_seeds=$2; shift 2 ;;
    --variants-seeds) variants_seeds=$2; shift 2 ;;
    --skip-build) build=0; shift ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --parts) parts=$2; shift 2 ;;
    *) echo "reproduce_paper.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
for p in ${parts//,/ }; do
  case ",$all_parts,$optional_parts," in *",$p,"*) ;; *) echo "reproduce_paper.sh: unknown part '$p' (parts: $all_parts; optional: $optional_parts)" >&2; exit 2 ;; esac
done
part() { case ",$parts," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }
py=/usr/bin/python3  # Debian's python3 (numpy, pandas, matplotlib, jupyter)
start=$(date +%s)
step() { echo "[$(( $(date +%s) - start )) s] $*" >&2; }

if [ "$build" = 1 ]; then
  step "build (Release)"
  scripts/build.sh release
fi
vantage=${VANTAGE_BIN:-$root/build/release/experiments/vantage}
[ -x "$vantage" ] || { echo "reproduce_paper.sh: no vantage binary at $vantage" >&2; exit 1; }
mkdir -p "$out"/{tables,figures,logs,sweeps}
has() { "$vantage" --help 2>&1 | grep -q "$1"; }

if part sim2; then
step "Sim2, all planners, $sim2_seeds seeds (Table II)"
"$vantage" run sim2 --seeds "$sim2_seeds" "${sets[@]}" --jobs "$jobs" --out "$out/sim2" >"$out/logs/sim2.log"
fi

if part sim1; then
step "Sim1 offset sweep, $sim1_seeds seeds (Figs. 9b, 10, 11)"
sed "s/^seeds: .*/seeds: $sim1_seeds/" configs/sweeps/sim1_offsets.yaml >"$out/sweeps/sim1_offsets.yaml"
"$vantage" sweep "$out/sweeps/sim1_offsets.yaml" "${sets[@]}" --jobs "$jobs" --out "$out/sim1" >"$out/logs/sim1.log"
fi

if part mapping; then
step "mapping evaluation, $mapping_seeds seeds (Fig. 7)"
if has map-eval; then
  "$vantage" map-eval --seeds "$mapping_seeds" "${sets[@]}" --jobs "$jobs" --out "$out/mapping" >"$out/logs/mapping.log"
else
  echo "  (this vantage has no map-eval: running mapping_eval per planner instead)" >&2
  "$vantage" run mapping_eval --seeds "$mapping_seeds" "${sets[@]}" --jobs "$jobs" --out "$out/mapping" >"$out/logs/mapping.log"
fi
fi

if part mapping_variants && has map-eval; then
step "mapping evaluation per Fisher computation and block, $mapping_seeds seeds (issue 15)"
for spec in "paper full" "paper position" "release full" "release_uncertainty full"; do
  set -- $spec
  "$vantage" map-eval --seeds "$mapping_seeds" "${sets[@]}" --set "map.fisher=$1" --set "map.block=$2" \
    --jobs "$jobs" --out "$out/mapping_variants/$1_$2" >"$out/logs/mapping_variants_$1_$2.log"
done
fi

if part ablation; then
step "solver x degree ablation, $ablation_seeds seeds"
sed "s/^seeds: .*/seeds: $ablation_seeds/" configs/sweeps/solver_degree.yaml >"$out/sweeps/solver_degree.yaml"
"$vantage" sweep "$out/sweeps/solver_degree.yaml" "${sets[@]}" --jobs "$jobs" --out "$out/ablation" >"$out/logs/ablation.log"
fi

if part variants; then
step "IGLOV presets paper / release / release_fixed, $variants_seeds seeds (issue 15)"
sed "s/^seeds: .*/seeds: $variants_seeds/" configs/sweeps/iglov_variants.yaml >"$out/sweeps/iglov_variants.yaml"
"$vantage" sweep "$out/sweeps/iglov_variants.yaml" "${sets[@]}" --jobs "$jobs" --out "$out/iglov_variants" >"$out/logs/iglov_variants.log"
fi

if part variants_axes; then
step "IGLOV paper preset: θ_max × λ_d reading, $variants_seeds seeds (issue 15)"
sed "s/^seeds: .*/seeds: $variants_seeds/" configs/sweeps/iglov_variants_paper_axes.yaml >"$out/sweeps/iglov_variants_paper_axes.yaml"
"$vantage" sweep "$out/sweeps/iglov_variants_paper_axes.yaml" "${sets[@]}" --jobs "$jobs" --out "$out/iglov_axes" >"$out/logs/iglov_axes.log"
fi

if part regression; then
if has regression-eval; then
  step "regression accuracy (Fig. 8)"
  "$vantage" regression-eval --out "$out/regression" >"$out/logs/regression.log"
else
  step "regression-eval not available in this vantage: Fig. 8 skipped"
fi
fi

if part worlds; then
if has world-stats; then
  step "world surface shares of the fixed forward camera (Figs. 9a, 13a top views)"
  mkdir -p "$out/worlds"
  for spec in "sim1 0.6" "sim1 0.3" "sim1 0.0" "sim1 -0.3" "sim1 -0.6" "sim2 0.0" "mapping_eval 0.0"; do
    set -- $spec
    csv=$(printf "%s/worlds/%s_offset_%+.1f.csv" "$out" "$1" "$2")
    "$vantage" world-stats "$1" --offset "$2" --csv "$csv" >"${csv%.csv}.txt" 2>>"$out/logs/worlds.log"
  done
fi
fi

if part map_layers; then
step "information map layers (Fig. 6)"
"$vantage" map-stats --export-dir "$out/map_layers" >"$out/logs/map_layers.log"
fi

if part bench; then
step "planning benchmark (Fig. 12)"
bench=$root/build/release/bench/planning/vantage_planning_bench
if [ -x "$bench" ]; then
  mkdir -p "$out/bench"
  "$bench" --benchmark_format=json --benchmark_out_format=json \
    --benchmark_out="$out/bench/vantage_planning_bench.json" >/dev/null
else
  echo "  (no $bench: Fig. 12 skipped; build with benchmarks on)" >&2
fi
fi

if part frames; then
step "frame strips: PAS and IGLOV on Sim2 with the image backend, 640x480, every 15th frame (Fig. 14)"
for planner in pas iglov; do
  "$vantage" export sim2 --planner "$planner" --set camera.model=images --set experiment.max_time=20 \
    --frames 15 "${sets[@]}" --out "$out/frames/$planner" >"$out/logs/frames_$planner.log"
done
fi

if part sensing; then
step "sensing check: features vs images backend on 30 m of the slam-check paths (Fig. 14)"
mkdir -p "$out/sensing"
"$vantage" slam-check --backends features,images --cases forward,half_water,water_dominated \
  --length 30 "${sets[@]}" --frames-csv "$out/sensing/sensing_frames.csv" \
  >"$out/sensing/sensing_check.tsv" 2>"$out/logs/sensing.log"
fi

step "tables (Markdown + LaTeX)"
for spec in "sim2 table2" "sim2 table3" "sim1 offset" "ablation ablation" "iglov_variants ablation" \
            "iglov_axes ablation"; do
  set -- $spec
  [ -d "$out/$1/runs" ] || continue
  for fmt in md latex; do
    ext=$fmt; [ "$fmt" = latex ] && ext=tex
    "$vantage" table "$out/$1" --layout "$2" --format "$fmt" >"$out/tables/$1_$2.$ext" \
      2>>"$out/logs/tables.log" || echo "  table $1 $2 ($fmt) failed, see logs/tables.log" >&2
  done
done
# Offsets grouped by the sweep's key (experiment.offset).
for fmt in md latex; do
  ext=$fmt; [ "$fmt" = latex ] && ext=tex
  "$vantage" table "$out/sim1" --layout custom --group-by planner.name,experiment.offset \
    --metrics ape_mean,ape_rmse --format "$fmt" >"$out/tables/sim1_by_offset.$ext" \
    2>>"$out/logs/tables.log" || true
done
if [ -d "$out/mapping/runs" ] && has map-eval; then
  for fmt in md latex; do
    ext=$fmt; [ "$fmt" = latex ] && ext=tex
    "$vantage" table "$out/mapping" --layout custom --group-by gain.layer --metrics ape_mean,ape_rmse \
      --format "$fmt" >"$out/tables/mapping_layers.$ext" 2>>"$out/logs/tables.log" || true
  done
fi

step "figures (notebooks)"
abs_out=$(cd "$out" && pwd)
( cd notebooks && PYDEVD_DISABLE_FILE_VALIDATION=1 VANTAGE_RESULTS="$abs_out" \
    VANTAGE_FIGURES="$abs_out/figures" jupyter nbconvert --to notebook --execute \
    --ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.timeout=600 \
    --output-dir "$abs_out/logs/notebooks" ./*.ipynb ) 2>"$out/logs/notebooks.log"

total=$(( $(date +%s) - start ))
step "report"
"$py" scripts/make_report.py "$out" --runtime-s "$total" --parts "$parts"
echo "reproduce_paper.sh: done in $total s ($(( total / 60 )) min); see $out/REPORT.md" >&2

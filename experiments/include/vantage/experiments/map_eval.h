#pragma once
// Mapping evaluation (paper Sec. V-B, Fig. 7): the same run (configs/scenarios/mapping_eval.yaml,
// a 6 m straight line with grass on the left and textureless ground on the right) planned by
// one planner (map_eval.planner, rsdt: the paper's "regular sampling") with the gain summed
// over the Fisher-only, distribution-only and weighted map layers (map_eval.layers, each a
// value of gain.layer), repeated over seeds. The runs are an ordinary sweep
// (gain.layer × planner.name × seeds): records in <out>/runs, artifacts in <out>/artifacts.
//
// Usage:
//   MapEvalOptions o; o.out_dir = "results/map_eval"; o.seeds = 5;
//   StatusOr<MapEvalResult> r = RunMapEval(config, o);
//   std::cout << r->table;

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/config.h"
#include "vantage/experiments/results.h"
#include "vantage/experiments/sweep.h"

namespace vantage {

struct MapEvalOptions {
  int seeds = 0;        // seeds 0..N-1; 0: experiment.seeds of the config
  int jobs = 1;         // parallel runs
  std::string out_dir;  // required
  // Called after each finished run (e.g. a progress line); may be empty.
  std::function<void(const SweepProgress&, const RunRecord&)> on_run_finished;
};

struct LandingPointRow {
  std::string layer;
  std::uint64_t seed = 0;
  double time = 0.0, x = 0.0, y = 0.0, z = 0.0;
};

struct MapEvalResult {
  std::vector<RunRecord> records;               // this evaluation's runs, sorted by run id
  std::vector<LandingPointRow> landing_points;  // layer order of map_eval.layers, then seed, time
  std::string table;  // APE mean / RMSE per layer (mean ± 95% CI, failures k/N), Markdown
};

// Validates every run's config before running (errors name the key), runs the sweep
// (resumable: runs with a record are skipped), writes <out>/landing_points.csv atomically.
StatusOr<MapEvalResult> RunMapEval(const Config& config, const MapEvalOptions& options);

}  // namespace vantage

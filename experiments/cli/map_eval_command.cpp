// vantage map-eval — the paper's Fig. 7 study (docs/evaluations.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "vantage/experiments/experiment.h"
#include "vantage/experiments/map_eval.h"

namespace vantage::cli {

void RegisterMapEvalCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string config = "mapping_eval";
    int seeds = 0;
    int jobs = 1;
    std::string out = "results/map_eval";
    std::vector<std::string> overrides;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "map-eval",
      "One straight-line run planned on the Fisher, distribution and weighted maps (Fig. 7)");
  cmd->add_option("config", args->config, "config file or embedded name (default: mapping_eval)");
  cmd->add_option("--seeds", args->seeds, "seeds per layer (default: experiment.seeds)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs", args->jobs, "parallel runs")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--out", args->out, "output folder (runs/, artifacts/, landing_points.csv)")->capture_default_str();
  cmd->add_option("--set", args->overrides, "override a config key: key.path=value (repeatable)");
  cmd->callback([args, &exit_code] {
    StatusOr<Config> config = LoadExperimentConfig(args->config, args->overrides);
    if (!config.ok()) {
      std::cerr << "vantage map-eval: " << config.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    MapEvalOptions options;
    options.seeds = args->seeds;
    options.jobs = args->jobs;
    options.out_dir = args->out;
    options.on_run_finished = [](const SweepProgress& p, const RunRecord& r) {
      std::fprintf(stderr, "[%d/%d] %s: %s%s%s (%.1f s)\n", p.finished + p.skipped, p.total,
                   r.run_id.c_str(), std::string(vantage::Name(r.outcome)).c_str(), r.message.empty() ? "" : " — ",
                   r.message.c_str(), r.wall_time_seconds);
    };
    StatusOr<MapEvalResult> result = RunMapEval(*config, options);
    if (!result.ok()) {
      std::cerr << "vantage map-eval: " << result.status().message() << "\n";
      const StatusCode code = result.status().code();
      exit_code.value =
          code == StatusCode::kInvalidArgument || code == StatusCode::kNotFound ? 2 : 1;
      return;
    }
    std::cout << result->table;
    for (const RunRecord& r : result->records) {
      if (r.outcome == RunOutcome::kError)
        std::cerr << "error in " << r.run_id << ": " << r.message << "\n";
    }
    std::cerr << result->landing_points.size() << " landing points in " << args->out
              << "/landing_points.csv\n";
    exit_code.value = 0;
  });
}

}  // namespace vantage::cli

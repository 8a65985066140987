// vantage export — one run with all artifacts (docs/evaluations.md).
#include <iostream>
#include <memory>

#include "commands.h"
#include "vantage/experiments/experiment.h"
#include "vantage/experiments/export.h"

namespace vantage::cli {

void RegisterExportCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string config;
    std::string planner;
    std::uint64_t seed = 0;
    std::string out;
    int frames = 0;
    std::vector<std::string> overrides;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export",
                                     "One run with all artifacts: TUM trajectories, gimbal curves, "
                                     "planning times, map layers (.ot, CSV)");
  cmd->add_option("config", args->config, "config file or embedded name (sim1, sim2, mapping_eval)")
      ->required();
  cmd->add_option("--planner", args->planner, "planner (default: planner.name)");
  cmd->add_option("--seed", args->seed, "seed of the run")->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--frames", args->frames,
                  "also write every N-th camera frame as a TUM RGB-D dataset (tum_rgbd/)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->overrides, "override a config key: key.path=value (repeatable)");
  cmd->callback([args, &exit_code] {
    std::vector<std::string> overrides = args->overrides;
    if (!args->planner.empty()) overrides.push_back("planner.name=" + args->planner);
    StatusOr<Config> config = LoadExperimentConfig(args->config, overrides);
    if (!config.ok()) {
      std::cerr << "vantage export: " << config.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    ExportOptions options;
    options.seed = args->seed;
    options.out_dir = args->out;
    options.frames_every = args->frames;
    StatusOr<ExportSummary> s = ExportRun(*config, options);
    if (!s.ok()) {
      std::cerr << "vantage export: " << s.status().message() << "\n";
      const StatusCode code = s.status().code();
      exit_code.value =
          code == StatusCode::kInvalidArgument || code == StatusCode::kNotFound ? 2 : 1;
      return;
    }
    std::cout << "run " << vantage::Name(s->record.outcome)
              << (s->record.message.empty() ? "" : " (" + s->record.message + ")") << "; ape_rmse "
              << (s->record.metrics.count("ape_rmse")
                      ? std::to_string(s->record.metrics.at("ape_rmse"))
                      : "n/a")
              << " m; map layers seen from (" << s->final_camera.x() << ", " << s->final_camera.y()
              << ", " << s->final_camera.z() << ")\n";
    for (const std::string& f : s->files) std::cout << "  " << f << "\n";
    exit_code.value = 0;
  });
}

}  // namespace vantage::cli

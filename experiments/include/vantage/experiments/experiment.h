#pragma once
// Experiment: one configured closed-loop run, and the configuration layering around it.
//
// LoadExperimentConfig() layers, in order: the embedded configs/defaults.yaml (the schema),
// an optional scenario/config file (a path on disk, or the name of an embedded config such as
// "sim2" for configs/scenarios/sim2.yaml), the run's grid parameters, then --set overrides.
// RunExperiment() runs the closed loop for one RunSpec and returns its self-describing record;
// it never throws and never exits: a failed run is a record with outcome kError and a message.

#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/config.h"
#include "vantage/experiments/results.h"
#include "vantage/experiments/sweep.h"

namespace vantage {

// The embedded defaults, then `config_file` ("" for none), then `overrides` ("key=value").
StatusOr<Config> LoadExperimentConfig(const std::string& config_file,
                                      const std::vector<std::string>& overrides);

// Resolves a config reference: an existing file path, or an embedded name ("sim2" ->
// configs/scenarios/sim2.yaml, "worlds/sim2" -> configs/worlds/sim2.yaml). Returns the text
// and the name to report in messages.
StatusOr<std::pair<std::string, std::string>> ResolveConfigText(const std::string& reference);

// Checks a resolved config the way a run would read it (types, ranges, planner and solver
// names and options, the world file) without running anything.
Status ValidateExperimentConfig(const Config& config);

// The RunSpec parameter `vantage run`/`sweep` add to every run: the hash of the base config,
// so that records of different configurations never share an id. Not a config key.
inline constexpr const char* kConfigHashParam = "config";

// Runs one grid point: `base` with spec.params applied, seeded with spec.seed. If
// `artifacts_dir` is non-empty, per-run artifacts (trajectories, gimbal log, resolved config)
// are written to <artifacts_dir>/<run id>/.
RunRecord RunExperiment(const Config& base, const RunSpec& spec, const std::string& artifacts_dir);

}  // namespace vantage

#pragma once
// RunRecord: the self-describing result of one experiment run, and its storage.
//
// One record per run, stored as one JSON object in `<out>/runs/<run_id>.json` (written to a
// temporary file and renamed, so a killed sweep never leaves a truncated record) and gathered
// into tables by `vantage table`. Records carry their provenance — vantage version and git
// SHA, config hash, seed, host, wall time — and all parameters that define the run, so a
// merged table of many shards remains interpretable on its own.
//
// Usage:
//   RunRecord r;
//   r.run_id = spec.id; r.params = spec.params; r.seed = spec.seed;
//   r.metrics["ape_rmse"] = 0.17;
//   VANTAGE_RETURN_IF_ERROR(WriteRunRecord(r, "results/sim2"));
//   StatusOr<std::vector<RunRecord>> all = ReadRunRecords({"results/sim2", "results/shard1"});

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"

namespace vantage {

enum class RunOutcome {
  kOk,            // ran to the end of the trajectory
  kTrackingLost,  // SLAM lost tracking (the paper's × markers); failure_* fields are set
  kError,         // the run could not be carried out (bad config, numeric failure); see message
};
constexpr std::array<EnumName<RunOutcome>, 3> EnumNames(RunOutcome) {
  return {{{RunOutcome::kOk, "ok"},
           {RunOutcome::kTrackingLost, "tracking_lost"},
           {RunOutcome::kError, "error"}}};
}
bool ParseRunOutcome(const std::string& s, RunOutcome* out);

struct RunRecord {
  std::string run_id;                         // stable id derived from params + seed
  std::map<std::string, std::string> params;  // the grid point: scenario, planner, solver, ...
  std::uint64_t seed = 0;
  RunOutcome outcome = RunOutcome::kError;
  std::string message;
  std::map<std::string, double> metrics;  // ape_rmse, ape_mean, ..., planning_time_mean_ms, ...
  double failure_time = 0.0;              // [s] when tracking was lost
  double failure_x = 0.0, failure_y = 0.0, failure_z = 0.0;  // ground-truth position then
  // Provenance.
  std::string version, git_sha, host, config_hash;
  double wall_time_seconds = 0.0;
};

// JSON text of a record (one line) and back. Doubles are written with 17 significant digits
// so that a record reads back bit-identical.
std::string RunRecordToJson(const RunRecord& r);
StatusOr<RunRecord> RunRecordFromJson(const std::string& json, const std::string& source);

// The metrics a closed-loop run (RunExperiment) writes into its record, with what each
// measures: the names `vantage table --metrics` accepts (also listed in its --help).
struct MetricInfo {
  const char* name;
  const char* what;
};
const std::vector<MetricInfo>& RunMetrics();

// Metrics that measure the machine, not the result: a name containing "time" and ending in
// "_ms" (planning_time_mean_ms). They may differ between two copies of one run.
bool IsTimingMetric(const std::string& name);

// Atomically writes `<dir>/runs/<run_id>.json` (creating folders).
Status WriteRunRecord(const RunRecord& r, const std::string& dir);
bool RunRecordExists(const std::string& dir, const std::string& run_id);
// Reads every record under `<dir>/runs/` of each dir, sorted by run_id; a run_id present in
// several dirs with different content is an error (shards must be disjoint); wall time, host
// and timing metrics (IsTimingMetric) are not compared.
StatusOr<std::vector<RunRecord>> ReadRunRecords(const std::vector<std::string>& dirs);

// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
Status WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace vantage

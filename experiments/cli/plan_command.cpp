// vantage plan: offline view planning along a base trajectory over a fixed SLAM map.
//
//   vantage plan --map POINTS --trajectory TRAJ [--planner iglov] [--solver gd] [--degree 6]
//                [--horizon 6] [--set key=value ...] [--resolution 0.4] [--json]
//
// POINTS: CSV `x,y,z[,id]` or PLY (vantage/io/point_file.h); TRAJ: TUM poses of the robot base
// (x forward, z up). For pose k the planner sees the map, pose k, the next `horizon` positions
// of the trajectory as the predicted positions (the motion direction comes from them) and the
// finite-difference velocity. Prints one record per pose: CSV (default) or a JSON array.
//
// --set takes the planner keys of `vantage run --set` (docs/configs.md: sampling.*, gain.*,
// horizon.*, polynomial.*, solver.*, ...); keys not set keep the Options structs' defaults.
//
// Exit codes: 0 all rows planned; 1 bad input file, unwritable output, or any row FAILED
// (the rows are still printed); 2 bad options: --degree < 1, --solver '', --horizon outside
// [1, 100], a key given both as a flag and as --set, twice as --set, or unknown.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "vantage/experiments/json_number.h"
#include "vantage/experiments/planner_factory.h"
#include "vantage/io/point_file.h"
#include "vantage/map/information_map.h"
#include "vantage/metrics/base_trajectory.h"
#include "vantage/planning/planner.h"

namespace vantage::cli {
namespace {

struct PlanArgs {
  std::string map_path;
  std::string trajectory_path;
  std::string planner = "iglov";
  std::string solver;
  int degree = -1;  // only used when given (degree_given)
  int horizon = 6;  // L (Table I)
  bool solver_given = false;
  bool degree_given = false;
  bool horizon_given = false;
  double resolution = 0.4;
  std::vector<std::string> options;      // --set key=value
  std::vector<std::string> old_options;  // --option (removed: the keys changed)
  bool json = false;
};

std::string CsvField(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The solver's Summary of one cycle (null for planners without a horizon solver).
nlohmann::ordered_json SummaryJson(const std::optional<SolverSummary>& s) {
  if (!s) return nullptr;
  nlohmann::ordered_json j;
  j["solver"] = s->solver;
  j["termination"] = vantage::Name(s->termination);
  j["message"] = s->message;
  j["iterations"] = s->iterations;
  j["evaluations"] = s->evaluations;
  j["initial_objective"] = JsonNumber(s->initial_objective);
  j["final_objective"] = JsonNumber(s->final_objective);
  j["wall_time_seconds"] = JsonNumber(s->wall_time_seconds);
  return j;
}

// One pose's plan as a JSON object (one line of the `--json` array).
nlohmann::ordered_json PlanJson(double time, const PlanResult& r) {
  nlohmann::ordered_json j;
  j["t"] = JsonNumber(time);
  j["landing_point"] = {JsonNumber(r.landing_point.x()), JsonNumber(r.landing_point.y()),
                        JsonNumber(r.landing_point.z())};
  j["yaw"] = JsonNumber(r.yaw);
  j["pitch"] = JsonNumber(r.pitch);
  j["objective"] = JsonNumber(r.objective);
  j["status"] = vantage::Name(r.status);
  j["message"] = r.message;
  j["planning_time_seconds"] = JsonNumber(r.planning_time_seconds);
  j["summary"] = SummaryJson(r.solver_summary);
  return j;
}

// The keys each planner reads, from their declarations (vantage/experiments/planner_factory.h).
std::string PlannerOptionsHelp() {
  constexpr size_t kWidth = 96;  // wrap column of the help text
  std::string out =
      "Planner options (--set key=value, the keys of `vantage run --set`; defaults: the Options\n"
      "structs', i.e. the paper's Table I; angles in degrees; docs/configs.md has them all):\n";
  std::set<std::string> common;
  for (const OptionInfo& o : PlannerOptionInfo("pas")) common.insert(o.key);
  std::vector<std::pair<std::string, std::vector<OptionInfo>>> groups = {{"all planners", {}}};
  for (const OptionInfo& o : PlannerOptionInfo("pas")) groups[0].second.push_back(o);
  for (const std::string& name : PlannerNames()) {
    std::vector<OptionInfo> own;
    for (const OptionInfo& o : PlannerOptionInfo(name)) {
      if (!common.count(o.key)) own.push_back(o);
    }
    if (!own.empty()) groups.emplace_back(name, std::move(own));
  }
  for (const auto& [group, options] : groups) {
    std::string line = "  " + group + ":";
    for (size_t i = 0; i < options.size(); ++i) {
      const OptionInfo& o = options[i];
      std::string item = " ";
      item += o.key;
      if (!o.choices.empty()) {
        std::string c;  // "a | b" -> "a|b"
        for (size_t p = 0; p < o.choices.size(); ++p) {
          if (o.choices.compare(p, 3, " | ") == 0) {
            c += '|';
            p += 2;
          } else {
            c += o.choices[p];
          }
        }
        item += " (";  // appended piecewise: g++ 12 -Wrestrict false positive on " (" + c
        item += c;
        item += ")";
      } else if (!o.unit.empty() && o.unit != "deg") {
        item += " [";
        item += o.unit;
        item += "]";
      }
      if (i + 1 < options.size()) item += ",";
      if (line.size() + item.size() > kWidth) {
        out += line + "\n";
        line = "   ";
      }
      line += item;
    }
    out += line + "\n";
  }
  return out +
         "Output: one CSV row (or JSON object) per pose with the status, landing point, yaw, "
         "pitch,\n"
         "the objective of Eq. 20 (can be positive: docs/planning.md) and the planning time.";
}

// --horizon bounds: L future poses are handed to the planner per pose (Table I: L = 6); the
// horizon problem grows with L, so a huge L is a memory error rather than a plan.
constexpr int kMaxHorizon = 100;

// The planner's keys from --set and the dedicated flags; nullopt (after a message) when the
// arguments conflict or are out of range.
std::optional<PlannerParams> PlannerParamsOf(const PlanArgs& a) {
  if (!a.old_options.empty()) {
    std::cerr << "vantage plan: --option was replaced by --set with the configuration keys of "
                 "`vantage run` (e.g. --set horizon.lambda_smo=0.2; docs/configs.md)\n";
    return std::nullopt;
  }
  PlannerParams params;
  for (const std::string& kv : a.options) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "vantage plan: --set '" << kv << "' is not key=value\n";
      return std::nullopt;
    }
    const std::string key = kv.substr(0, eq);
    if (params.count(key) != 0) {
      std::cerr << "vantage plan: --set " << key << " is given twice\n";
      return std::nullopt;
    }
    params[key] = kv.substr(eq + 1);
  }
  // A value given both as a dedicated flag and as --set is a conflict, not a silent choice.
  const struct {
    const char* flag;
    const char* key;
    bool given;
    std::string value;
  } flags[] = {{"solver", "solver.name", a.solver_given, a.solver},
               {"degree", "polynomial.degree", a.degree_given, std::to_string(a.degree)},
               {"horizon", "horizon.length", a.horizon_given, std::to_string(a.horizon)}};
  for (const auto& f : flags) {
    const auto it = params.find(f.key);
    if (it == params.end()) continue;
    if (std::string(f.flag) == "horizon" && !f.given) {
      std::cerr << "vantage plan: --set horizon.length=" << it->second
                << ": use --horizon (it also sets how many future poses are given)\n";
      return std::nullopt;
    }
    if (f.given) {
      std::cerr << "vantage plan: --" << f.flag << " " << f.value << " conflicts with --set "
                << f.key << "=" << it->second << "\n";
      return std::nullopt;
    }
  }
  if (a.solver_given && a.solver.empty()) {
    std::cerr << "vantage plan: --solver must not be empty (e.g. gd)\n";
    return std::nullopt;
  }
  if (a.degree_given && a.degree < 1) {
    std::cerr << "vantage plan: --degree must be >= 1 (got " << a.degree << ")\n";
    return std::nullopt;
  }
  if (a.horizon < 1 || a.horizon > kMaxHorizon) {
    std::cerr << "vantage plan: --horizon must be in [1, " << kMaxHorizon << "] (got " << a.horizon
              << ")\n";
    return std::nullopt;
  }
  if (a.solver_given) params["solver.name"] = a.solver;
  if (a.degree_given) params["polynomial.degree"] = std::to_string(a.degree);
  if (a.planner == "iglov") params["horizon.length"] = std::to_string(a.horizon);
  return params;
}

// The information map of the point file; *exit_code is set on failure (1: the file, 2: the
// options).
std::optional<InformationMap> MapOf(const PlanArgs& a, int* exit_code) {
  auto points = ReadPointFile(a.map_path);
  if (!points.ok()) {
    std::cerr << "vantage plan: " << points.status().ToString() << "\n";
    *exit_code = 1;
    return std::nullopt;
  }
  InformationMapOptions map_options;
  map_options.resolution = a.resolution;
  auto map = InformationMap::Create(map_options);
  if (!map.ok()) {
    std::cerr << "vantage plan: " << map.status().ToString() << "\n";
    *exit_code = 2;
    return std::nullopt;
  }
  for (const MapPoint& p : *points) {
    if (Status s = map->Insert(p.id, p.position); !s.ok()) {
      std::cerr << "vantage plan: " << a.map_path << ": point id " << p.id << ": " << s.ToString()
                << "\n";
      *exit_code = 1;
      return std::nullopt;
    }
  }
  return std::move(*map);
}

// The planner's input at pose k: up to `horizon` future positions and a finite-difference
// velocity (forward, or backward at the last pose).
PlanningInput InputAt(const std::vector<StampedBasePose>& traj, size_t k, int horizon,
                      const InformationMap& map) {
  PlanningInput in;
  in.map = &map;
  in.time = traj[k].time;
  in.base_pose = traj[k].pose;
  for (size_t j = k + 1; j < traj.size() && j <= k + static_cast<size_t>(horizon); ++j) {
    in.future_base_positions.push_back(traj[j].pose.translation());
  }
  const size_t i0 = k + 1 < traj.size() ? k : (k > 0 ? k - 1 : k);
  const size_t i1 = k + 1 < traj.size() ? k + 1 : k;
  if (i1 > i0) {
    in.base_velocity = (traj[i1].pose.translation() - traj[i0].pose.translation()) /
                       (traj[i1].time - traj[i0].time);
  }
  return in;
}

// One CSV row (the header is printed by RunPlan).
void PrintCsvRow(double time, const PlanResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%.9f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.9g,%.4f,", time,
                std::string(vantage::Name(r.status)).c_str(), r.landing_point.x(),
                r.landing_point.y(), r.landing_point.z(), r.yaw, r.pitch, r.objective,
                r.planning_time_seconds * 1e3);
  std::cout << buf << CsvField(r.message) << ","
            << CsvField(r.solver_summary ? r.solver_summary->BriefReport() : "") << "\n";
}

int RunPlan(const PlanArgs& a) {
  const std::optional<PlannerParams> params = PlannerParamsOf(a);
  if (!params) return 2;
  const MapOptionSource source(*params, "--set");
  auto planner = CreatePlanner(a.planner, source);
  Status st = planner.ok() ? source.CheckAllUsed() : planner.status();
  if (!st.ok()) {
    std::cerr << "vantage plan: " << st.ToString() << "\n";
    return 2;
  }
  int exit_code = 0;
  const std::optional<InformationMap> map = MapOf(a, &exit_code);
  if (!map) return exit_code;
  auto trajectory = ReadTumBaseTrajectory(a.trajectory_path);
  if (!trajectory.ok()) {
    std::cerr << "vantage plan: " << trajectory.status().ToString() << "\n";
    return 1;
  }
  const std::vector<StampedBasePose>& traj = *trajectory;
  std::cout << (a.json ? "[\n" : "t,status,x,y,z,yaw,pitch,objective,planning_time_ms,message,summary\n");
  std::size_t failed = 0;
  for (size_t k = 0; k < traj.size(); ++k) {
    const PlanningInput in = InputAt(traj, k, a.horizon, *map);
    const PlanResult r = (*planner)->Plan(in);
    if (r.status == PlanStatus::kFailed) ++failed;
    if (a.json) {
      std::cout << "  " << PlanJson(in.time, r).dump() << (k + 1 < traj.size() ? "," : "") << "\n";
    } else {
      PrintCsvRow(in.time, r);
    }
  }
  if (a.json) std::cout << "]\n";
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "vantage plan: error writing the output\n";
    return 1;
  }
  if (failed > 0) {
    std::cerr << "vantage plan: " << failed << " of " << traj.size()
              << " poses FAILED (see the status and message columns)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void RegisterPlanCommand(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan", "Plan gimbal views along a base trajectory over a SLAM point map");
  cmd->add_option("--map", args->map_path, "SLAM map points (CSV x,y,z[,id] or PLY)")->required();
  cmd->add_option("--trajectory", args->trajectory_path, "TUM trajectory of the robot base")
      ->required();
  std::string planners;
  for (const std::string& n : PlannerNames()) planners += (planners.empty() ? "" : ", ") + n;
  cmd->add_option("--planner", args->planner, "Planner: " + planners)->capture_default_str();
  CLI::Option* solver =
      cmd->add_option("--solver", args->solver, "iglov: solver registry name (default gd)");
  CLI::Option* degree =
      cmd->add_option("--degree", args->degree, "iglov: polynomial degree n >= 1 (default 6)");
  CLI::Option* horizon = cmd->add_option("--horizon", args->horizon,
                                         "Horizon length L in [1, 100] (future poses given)")
                             ->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Voxel edge [m]")->capture_default_str();
  cmd->add_option("--set", args->options,
                  "Planner option key=value, repeatable: the keys of `vantage run --set` "
                  "(docs/configs.md); a key the planner does not read is an error naming it");
  cmd->add_option("--option", args->old_options, "Removed: use --set with the configuration keys")
      ->group("");
  cmd->footer(PlannerOptionsHelp());
  cmd->add_flag("--json", args->json, "JSON array instead of CSV");
  cmd->callback([args, solver, degree, horizon, &exit_code] {
    args->solver_given = solver->count() > 0;
    args->degree_given = degree->count() > 0;
    args->horizon_given = horizon->count() > 0;
    exit_code.value = RunPlan(*args);
  });
}

}  // namespace vantage::cli

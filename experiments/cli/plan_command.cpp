// vantage plan: offline view planning along a base trajectory over a fixed SLAM map.
//
//   vantage plan --map POINTS --trajectory TRAJ [--planner iglov] [--solver gd] [--degree 6]
//                [--horizon 6] [--option key=value ...] [--resolution 0.4] [--json]
//
// POINTS: CSV `x,y,z[,id]` or PLY (vantage/io/point_file.h); TRAJ: TUM poses of the robot base
// (x forward, z up). For pose k the planner sees the map, pose k, the next `horizon` positions
// of the trajectory as the predicted positions (the motion direction comes from them) and the
// finite-difference velocity. Prints one record per pose: CSV (default) or a JSON array.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "vantage/experiments/planner_factory.h"
#include "vantage/io/base_trajectory.h"
#include "vantage/io/point_file.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/planner.h"

namespace vantage::cli {
namespace {

struct PlanArgs {
  std::string map_path;
  std::string trajectory_path;
  std::string planner = "iglov";
  std::string solver;
  int degree = -1;  // -1: the planner's default
  int horizon = 6;  // L (Table I)
  double resolution = 0.4;
  std::vector<std::string> options;
  bool json = false;
};

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string CsvField(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string SummaryJson(const std::optional<SolverSummary>& s) {
  if (!s) return "null";
  std::ostringstream o;
  o << "{\"solver\": " << JsonString(s->solver)
    << ", \"termination\": " << JsonString(TerminationTypeName(s->termination))
    << ", \"message\": " << JsonString(s->message) << ", \"iterations\": " << s->iterations
    << ", \"evaluations\": " << s->evaluations
    << ", \"initial_objective\": " << JsonNumber(s->initial_objective)
    << ", \"final_objective\": " << JsonNumber(s->final_objective)
    << ", \"wall_time_seconds\": " << JsonNumber(s->wall_time_seconds) << "}";
  return o.str();
}

int RunPlan(const PlanArgs& a) {
  PlannerParams params;
  for (const std::string& kv : a.options) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "vantage plan: --option '" << kv << "' is not key=value\n";
      return 2;
    }
    params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (!a.solver.empty()) params["solver"] = a.solver;
  if (a.degree >= 0) params["degree"] = std::to_string(a.degree);
  if (a.planner == "iglov") params["horizon"] = std::to_string(a.horizon);
  if (a.horizon < 1) {
    std::cerr << "vantage plan: --horizon must be >= 1\n";
    return 2;
  }
  auto planner = CreatePlanner(a.planner, params);
  if (!planner.ok()) {
    std::cerr << "vantage plan: " << planner.status().ToString() << "\n";
    return 2;
  }
  auto points = ReadPointFile(a.map_path);
  if (!points.ok()) {
    std::cerr << "vantage plan: " << points.status().ToString() << "\n";
    return 1;
  }
  auto trajectory = ReadTumBaseTrajectory(a.trajectory_path);
  if (!trajectory.ok()) {
    std::cerr << "vantage plan: " << trajectory.status().ToString() << "\n";
    return 1;
  }
  InformationMapOptions map_options;
  map_options.resolution = a.resolution;
  auto map = InformationMap::Create(map_options);
  if (!map.ok()) {
    std::cerr << "vantage plan: " << map.status().ToString() << "\n";
    return 2;
  }
  for (const MapPoint& p : *points) {
    if (Status s = map->Insert(p.id, p.position); !s.ok()) {
      std::cerr << "vantage plan: " << a.map_path << ": point id " << p.id << ": " << s.ToString()
                << "\n";
      return 1;
    }
  }
  const std::vector<StampedBasePose>& traj = *trajectory;
  if (a.json) {
    std::cout << "[\n";
  } else {
    std::cout << "t,status,x,y,z,yaw,pitch,objective,planning_time_ms,message,summary\n";
  }
  for (size_t k = 0; k < traj.size(); ++k) {
    PlanningInput in;
    in.map = &*map;
    in.time = traj[k].time;
    in.base_pose = traj[k].pose;
    for (size_t j = k + 1; j < traj.size() && j <= k + static_cast<size_t>(a.horizon); ++j) {
      in.future_base_positions.push_back(traj[j].pose.translation());
    }
    // Finite-difference velocity: forward, or backward at the last pose.
    const size_t i0 = k + 1 < traj.size() ? k : (k > 0 ? k - 1 : k);
    const size_t i1 = k + 1 < traj.size() ? k + 1 : k;
    if (i1 > i0) {
      in.base_velocity = (traj[i1].pose.translation() - traj[i0].pose.translation()) /
                         (traj[i1].time - traj[i0].time);
    }
    const PlanResult r = (*planner)->Plan(in);
    if (a.json) {
      std::cout << "  {\"t\": " << JsonNumber(in.time) << ", \"landing_point\": ["
                << JsonNumber(r.landing_point.x()) << ", " << JsonNumber(r.landing_point.y())
                << ", " << JsonNumber(r.landing_point.z()) << "], \"yaw\": " << JsonNumber(r.yaw)
                << ", \"pitch\": " << JsonNumber(r.pitch)
                << ", \"objective\": " << JsonNumber(r.objective)
                << ", \"status\": " << JsonString(PlanStatusName(r.status))
                << ", \"message\": " << JsonString(r.message)
                << ", \"planning_time_seconds\": " << JsonNumber(r.planning_time_seconds)
                << ", \"summary\": " << SummaryJson(r.solver_summary) << "}"
                << (k + 1 < traj.size() ? "," : "") << "\n";
    } else {
      char buf[512];
      std::snprintf(buf, sizeof(buf), "%.9f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.9g,%.4f,", in.time,
                    PlanStatusName(r.status), r.landing_point.x(), r.landing_point.y(),
                    r.landing_point.z(), r.yaw, r.pitch, r.objective,
                    r.planning_time_seconds * 1e3);
      std::cout << buf << CsvField(r.message) << ","
                << CsvField(r.solver_summary ? r.solver_summary->BriefReport() : "") << "\n";
    }
  }
  if (a.json) std::cout << "]\n";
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
  cmd->add_option("--solver", args->solver, "iglov: solver registry name (default gd)");
  cmd->add_option("--degree", args->degree, "iglov: polynomial degree n (default 6)");
  cmd->add_option("--horizon", args->horizon, "Horizon length L (future poses given)")
      ->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Voxel edge [m]")->capture_default_str();
  cmd->add_option("--option", args->options,
                  "Planner option key=value (see planner_factory.h), repeatable");
  cmd->add_flag("--json", args->json, "JSON array instead of CSV");
  cmd->callback([args, &exit_code] { exit_code.value = RunPlan(*args); });
}

}  // namespace vantage::cli

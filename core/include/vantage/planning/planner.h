#pragma once
// Planner: one interface for the IGLOV view planner and the baselines of Sec. V-C
// (PAS, USV, MST, RSDT).
//
// A planner sees only what a real robot has: the SLAM's estimated map and base pose, and the
// predicted future base positions (from the known trajectory or a constant-velocity model).
// It returns a view-landing-point (the intersection of the optical axis with the terrain) and
// the gimbal yaw/pitch that realise it.
//
// Usage:
//   PlanningInput in;
//   in.map = &slam_map;                 // vantage::InformationMap built from SLAM map points
//   in.base_pose = estimated_base_pose;  // world <- base, x forward, z up
//   in.future_base_positions = {...};    // k+1 .. k+L
//   PlanResult r = planner->Plan(in);
//   gimbal.Command(r.yaw, r.pitch);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/optim/solver.h"

namespace vantage {

class InformationMap;

struct PlanningInput {
  const InformationMap* map = nullptr;  // SLAM's estimated map; never ground truth
  double time = 0.0;                    // [s]
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  // estimated world <- base
  // Predicted base positions for the next steps (k+1 .. k+L); may be empty (then planners
  // that need a horizon predict with constant velocity from `base_velocity`).
  std::vector<Eigen::Vector3d> future_base_positions;
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();  // world frame [m/s]
  // The landing point commanded at the previous cycle (fixed p_k of the smoothness term).
  std::optional<Eigen::Vector3d> previous_landing_point;
};

enum class PlanStatus {
  kOk,
  kFallbackMotionDirection,  // empty map or all-zero gain: looking along the motion direction
  kFallbackSingleStep,       // horizon solver failed: single-step best point used
  kFailed,                   // invalid input (null map, non-finite pose)
};
constexpr std::array<EnumName<PlanStatus>, 4> EnumNames(PlanStatus) {
  return {{{PlanStatus::kOk, "OK"},
           {PlanStatus::kFallbackMotionDirection, "FALLBACK_MOTION_DIRECTION"},
           {PlanStatus::kFallbackSingleStep, "FALLBACK_SINGLE_STEP"},
           {PlanStatus::kFailed, "FAILED"}}};
}

struct PlanResult {
  PlanStatus status = PlanStatus::kFailed;
  std::string message;
  Eigen::Vector3d landing_point = Eigen::Vector3d::Zero();  // world frame
  double yaw = 0.0;                                         // gimbal yaw relative to the base [rad]
  double pitch = 0.0;  // gimbal pitch relative to the base [rad], positive looks down
  // Objective of the horizon problem (Eq. 20) at the returned points, lower is better; for
  // single-step planners the negated gain of the chosen point.
  double objective = 0.0;
  std::optional<SolverSummary> solver_summary;  // set by planners that run a solver
  double planning_time_seconds = 0.0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string Name() const = 0;
  // Non-const: planners may keep state between cycles (previous point, random generator).
  virtual PlanResult Plan(const PlanningInput& input) = 0;
  // Forget state between runs.
  virtual void Reset() {}
};

}  // namespace vantage

#pragma once
// Private to the planners (core/src/planning/*_planner.cpp): the pieces every planner shares —
// input validation, the current and predicted steps of the base, the motion-direction fallback,
// the final IK and timing. The planners themselves are declared in vantage/planning/planners.h.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "vantage/planning/planners.h"

namespace vantage::planner_detail {

using Clock = std::chrono::steady_clock;

// One step of the base: its (level) pose, the gimbal centre, the motion direction ψ and the
// ground height under the base.
struct Step {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
  double motion_yaw = 0.0;
  double ground = 0.0;
};

// The motion direction ψ of the current base pose (planners.h, "Common conventions").
double CurrentMotionYaw(const PlanningInput& in);
Step CurrentStep(const PlanningInput& in, const GimbalKinematics& gimbal);
// Steps k+1..k+L: given future positions first, then constant velocity.
std::vector<Step> PredictSteps(const PlanningInput& in, int L, const PlannerCommonOptions& common,
                               const GimbalKinematics& gimbal);

Status ValidateInput(const PlanningInput& in);
PlanResult Failed(const Status& s);
// IK from the current base pose and timing.
void Finish(const PlanningInput& in, const GimbalKinematics& gimbal, Clock::time_point start,
            PlanResult* r);

// Radius of the map region a sample grid reads around the camera [m].
double RegionRadius(const PlannerCommonOptions& c);
// kFallbackMotionDirection: the point fallback_distance ahead along ψ on the terrain.
PlanResult MotionDirectionFallback(const Step& now, const LocalInformation& local,
                                   const PlannerCommonOptions& c, std::string why);
// The landing point of a fixed view (base yaw `yaw`, pitch) on the ground plane, or along the
// axis at fallback_distance when the axis does not meet it.
Eigen::Vector3d FixedViewLandingPoint(const PlanningInput& in, const GimbalKinematics& g,
                                      double yaw, double pitch, double distance);

// The planner P after checking its options against their declarations (O::Schema()).
template <typename P, typename O>
StatusOr<std::unique_ptr<Planner>> Make(const O& o) {
  std::string error;
  if (!o.IsValid(&error)) return Status::InvalidArgument(error);
  return std::unique_ptr<Planner>(std::make_unique<P>(o));
}

// IGLOV as released (iglov_release_planner.cpp); `o` is already validated.
std::unique_ptr<Planner> MakeIglovReleasePlanner(IglovOptions o);

}  // namespace vantage::planner_detail

// The pieces every planner shares (planner_detail.h) and the common options.
#include <cmath>

#include "planner_detail.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace planner_detail {
namespace {

// Displacements shorter than this define no motion direction [m].
constexpr double kMinDisplacement = 1e-6;
// Speeds below this define no motion direction [m/s].
constexpr double kMinSpeed = 1e-6;

Eigen::Isometry3d LevelPose(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position;
  return T;
}

}  // namespace

double CurrentMotionYaw(const PlanningInput& in) {
  const Eigen::Vector3d base = in.base_pose.translation();
  if (!in.future_base_positions.empty()) {
    const Eigen::Vector3d d = in.future_base_positions.front() - base;
    if (d.head<2>().norm() > kMinDisplacement) return YawOf(d);
  }
  if (in.base_velocity.head<2>().norm() > kMinSpeed) return YawOf(in.base_velocity);
  return YawOf(in.base_pose.linear().col(0));
}

Step CurrentStep(const PlanningInput& in, const GimbalKinematics& gimbal) {
  Step s;
  s.base = in.base_pose;
  s.camera = gimbal.CenterInWorld(in.base_pose);
  s.motion_yaw = CurrentMotionYaw(in);
  s.ground = in.base_pose.translation().z();
  return s;
}

std::vector<Step> PredictSteps(const PlanningInput& in, int L, const PlannerCommonOptions& common,
                               const GimbalKinematics& gimbal) {
  std::vector<Step> steps;
  Eigen::Vector3d previous = in.base_pose.translation();
  double yaw = CurrentMotionYaw(in);
  for (int t = 0; t < L; ++t) {
    Eigen::Vector3d position;
    if (t < static_cast<int>(in.future_base_positions.size())) {
      position = in.future_base_positions[static_cast<size_t>(t)];
    } else {
      const Eigen::Vector3d last = in.future_base_positions.empty()
                                       ? in.base_pose.translation()
                                       : in.future_base_positions.back();
      const int extra = t - static_cast<int>(in.future_base_positions.size()) + 1;
      position = last + in.base_velocity * (extra * common.prediction_time_step);
    }
    const Eigen::Vector3d d = position - previous;
    if (d.head<2>().norm() > kMinDisplacement) yaw = YawOf(d);
    Step s;
    s.base = LevelPose(position, yaw);
    s.camera = gimbal.CenterInWorld(s.base);
    s.motion_yaw = yaw;
    s.ground = position.z();
    steps.push_back(s);
    previous = position;
  }
  return steps;
}

Status ValidateInput(const PlanningInput& in) {
  if (in.map == nullptr) return Status::InvalidArgument("planning input has no map");
  if (!in.base_pose.matrix().allFinite()) {
    return Status::InvalidArgument("planning input: non-finite base pose");
  }
  if (!in.base_velocity.allFinite()) {
    return Status::InvalidArgument("planning input: non-finite base velocity");
  }
  for (const Eigen::Vector3d& p : in.future_base_positions) {
    if (!p.allFinite())
      return Status::InvalidArgument("planning input: non-finite future position");
  }
  if (in.previous_landing_point && !in.previous_landing_point->allFinite()) {
    return Status::InvalidArgument("planning input: non-finite previous landing point");
  }
  return Status::Ok();
}

PlanResult Failed(const Status& s) {
  PlanResult r;
  r.status = PlanStatus::kFailed;
  r.message = s.ToString();
  return r;
}

void Finish(const PlanningInput& in, const GimbalKinematics& gimbal, Clock::time_point start,
            PlanResult* r) {
  auto angles = gimbal.Inverse(in.base_pose, r->landing_point);
  if (angles.ok()) {
    r->yaw = angles->yaw;
    r->pitch = angles->pitch;
    if (angles->clamped) {
      if (!r->message.empty()) r->message += "; ";
      r->message += "gimbal angles clamped to the joint limits";
    }
  } else {
    if (!r->message.empty()) r->message += "; ";
    r->message += angles.status().message();
  }
  r->planning_time_seconds = std::chrono::duration<double>(Clock::now() - start).count();
}

double RegionRadius(const PlannerCommonOptions& c) {
  return c.sampling.max_radius() + c.gain.neighborhood_radius + c.gain.surface_search_radius;
}

PlanResult MotionDirectionFallback(const Step& now, const LocalInformation& local,
                                   const PlannerCommonOptions& c, std::string why) {
  PlanResult r;
  r.status = PlanStatus::kFallbackMotionDirection;
  r.message = std::move(why);
  const Eigen::Vector2d xy =
      now.camera.head<2>() + SampleOffset(c.fallback_distance, 0.0, now.motion_yaw);
  r.landing_point = {xy.x(), xy.y(), LandingHeight(local, xy.x(), xy.y(), now.ground, c.gain)};
  r.objective = 0.0;
  return r;
}

Eigen::Vector3d FixedViewLandingPoint(const PlanningInput& in, const GimbalKinematics& g,
                                      double yaw, double pitch, double distance) {
  const double ground = in.base_pose.translation().z();
  if (auto p = g.LandingPointOnPlane(in.base_pose, yaw, pitch, ground)) return *p;
  return g.CenterInWorld(in.base_pose) +
         distance * (in.base_pose.linear() * GimbalKinematics::AxisInBase(yaw, pitch));
}

}  // namespace planner_detail

const OptionSchema<PlannerCommonOptions>& PlannerCommonOptions::Schema() {
  using O = PlannerCommonOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::sampling, SamplingOptions::Schema())
          .Include(&O::gain, GainOptions::Schema())
          // The planner's joint limits (the simulated gimbal's come from the world file).
          .Include(&O::gimbal, GimbalOptions::Schema(), "planner.")
          .Add({.key = "planner.fallback_distance", .unit = "m",
                .doc = "distance of the fallback (and PAS/USV) landing point from the camera",
                .lo = 0.0, .lo_open = true},
               &O::fallback_distance)
          .Add({.key = "planner.prediction_time_step", .unit = "s",
                .doc = "time step of the constant-velocity prediction (without future positions)",
                .lo = 0.0, .lo_open = true},
               &O::prediction_time_step);
  return s;
}

double FixedViewPitch(const PlannerCommonOptions& options) {
  return std::atan2(options.gimbal.mount_offset.z(), options.fallback_distance);
}

}  // namespace vantage

#pragma once
// Minimal TUM trajectory reader for the robot base (`vantage plan --trajectory TRAJ`).
//
// TUM format: one pose per line, `t tx ty tz qx qy qz qw` (whitespace-separated, quaternion
// world <- base, any norm > 0, normalised on read); empty lines and lines starting with '#'
// are skipped. Timestamps must be strictly increasing. Errors name the file and line.
//
// Usage:
//   auto traj = vantage::ReadTumBaseTrajectory("base.tum");
//   for (const auto& s : *traj) plan(s.time, s.pose);

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage {

struct StampedBasePose {
  double time = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

StatusOr<std::vector<StampedBasePose>> ReadTumBaseTrajectory(const std::string& path);

}  // namespace vantage

#pragma once
// StampedTrajectory: the pose sequence every trajectory metric works on.
//
// A trajectory is a list of poses T_i = [R_i | t_i] ∈ SE(3) (world-from-body: t_i is the body
// position in the world frame), each optionally stamped with a time t_i in seconds. Stamped
// trajectories (TUM, EuRoC) are associated by time; unstamped ones (KITTI) pair by index.
//
// Poses are stored as Eigen::Isometry3d. Rotations read from files are kept exactly as read
// (a KITTI 3×3 block is not re-orthonormalised, as in evo); inverses use the transpose of the
// rotation block, as evo's se3_inverse does.
//
//   vantage::StampedTrajectory t;
//   t.timestamps = {0.0, 0.1};
//   t.poses = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
//   if (vantage::Status s = t.Validate(); !s.ok()) { ... }

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage {

struct StampedTrajectory {
  // Seconds, one per pose; empty for an unstamped path (KITTI). Need not be sorted or unique
  // (evo accepts duplicates, e.g. in the TUM fr2/desk ground truth).
  std::vector<double> timestamps;
  std::vector<Eigen::Isometry3d> poses;
  // Where the poses came from, for error messages: the file and, per pose, its 1-based line
  // (filled by the readers; empty for trajectories built in code). Carried by Subset.
  std::string source;
  std::vector<std::size_t> source_lines;

  std::size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  bool IsStamped() const { return !timestamps.empty(); }

  // Position of pose i (the translation column).
  Eigen::Vector3d position(std::size_t i) const { return poses[i].translation(); }

  // "file:line" of pose i when known, else "pose i".
  std::string Location(std::size_t i) const;

  // Keeps only the poses (and stamps) at `indices`, in that order; indices may repeat.
  // Every index must be < size() (checked by assert; callers pass association results).
  StampedTrajectory Subset(const std::vector<std::size_t>& indices) const;

  // OK iff there is at least one pose, timestamps is empty or has one entry per pose, and all
  // stamps and pose entries are finite. The message names the first offending index.
  Status Validate() const;
};

// Rotation angle of the rotation block of a pose, in [0, π] radians: θ = 2·atan2(‖v‖, |w|) of
// the quaternion (w, v) extracted from the 3×3 block (Shepperd's method with the largest of
// trace / diagonal as pivot, as scipy's Rotation.from_matrix, which evo uses). Stable near 0
// and π, unlike acos((tr R − 1)/2).
double RotationAngle(const Eigen::Matrix3d& rotation);

// Unit quaternion (w ≥ 0) of a 3×3 rotation block, same extraction as RotationAngle.
Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& rotation);

}  // namespace vantage

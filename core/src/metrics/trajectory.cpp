#include "vantage/metrics/trajectory.h"

#include <array>
#include <cassert>
#include <cmath>
#include <string>

namespace vantage {

StampedTrajectory StampedTrajectory::Subset(const std::vector<std::size_t>& indices) const {
  StampedTrajectory out;
  out.poses.reserve(indices.size());
  if (IsStamped()) out.timestamps.reserve(indices.size());
  const bool has_lines = source_lines.size() == poses.size();
  out.source = source;
  if (has_lines) out.source_lines.reserve(indices.size());
  for (const std::size_t i : indices) {
    assert(i < poses.size());
    out.poses.push_back(poses[i]);
    if (IsStamped()) out.timestamps.push_back(timestamps[i]);
    if (has_lines) out.source_lines.push_back(source_lines[i]);
  }
  return out;
}

std::string StampedTrajectory::Location(std::size_t i) const {
  if (!source.empty() && i < source_lines.size()) {
    return source + ":" + std::to_string(source_lines[i]);
  }
  return "pose " + std::to_string(i);
}

Status StampedTrajectory::Validate() const {
  if (poses.empty()) return Status::InvalidArgument("trajectory has no poses");
  if (IsStamped() && timestamps.size() != poses.size()) {
    return Status::InvalidArgument("trajectory has " + std::to_string(timestamps.size()) +
                                   " timestamps for " + std::to_string(poses.size()) + " poses");
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (IsStamped() && !std::isfinite(timestamps[i])) {
      return Status::InvalidArgument("timestamp of pose " + std::to_string(i) + " is not finite");
    }
    if (!poses[i].matrix().allFinite()) {
      return Status::InvalidArgument("pose " + std::to_string(i) + " has non-finite entries");
    }
  }
  return Status::Ok();
}

Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& m) {
  // Shepperd's method: pivot on the largest of the three diagonal entries and the trace, so
  // the divisor-free component computed first is the largest one (well conditioned).
  const double trace = m.trace();
  const std::array<double, 4> decision = {m(0, 0), m(1, 1), m(2, 2), trace};
  std::size_t choice = 0;
  for (std::size_t c = 1; c < decision.size(); ++c) {
    if (decision[c] > decision[choice]) choice = c;
  }
  Eigen::Vector4d xyzw;
  if (choice == 3) {
    xyzw << m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1), 1.0 + trace;
  } else {
    const std::size_t i = choice;
    const std::size_t j = (i + 1) % 3;
    const std::size_t k = (j + 1) % 3;
    xyzw[static_cast<Eigen::Index>(i)] = 1.0 - trace + 2.0 * m(i, i);
    xyzw[static_cast<Eigen::Index>(j)] = m(j, i) + m(i, j);
    xyzw[static_cast<Eigen::Index>(k)] = m(k, i) + m(i, k);
    xyzw[3] = m(k, j) - m(j, k);
  }
  xyzw.normalize();
  if (xyzw[3] < 0.0) xyzw = -xyzw;
  return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}

double RotationAngle(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q = QuaternionFromRotation(rotation);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace vantage

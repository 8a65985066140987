#include "vantage/io/base_trajectory.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vantage {

StatusOr<std::vector<StampedBasePose>> ReadTumBaseTrajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::IoError(path + ": cannot open trajectory file");
  std::vector<StampedBasePose> poses;
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::vector<std::string> fields;
    std::string f;
    while (ss >> f) fields.push_back(f);
    if (fields.size() != 8) {
      return Status::ParseError(where + "expected 8 fields 't tx ty tz qx qy qz qw', got " +
                                std::to_string(fields.size()));
    }
    double v[8];
    for (size_t k = 0; k < 8; ++k) {
      const char* end = fields[k].data() + fields[k].size();
      auto r = std::from_chars(fields[k].data(), end, v[k]);
      if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v[k])) {
        return Status::ParseError(where + "field " + std::to_string(k + 1) + " '" + fields[k] +
                                  "' is not a finite number");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    // Quaternion norms below this are treated as zero (no rotation can be recovered).
    constexpr double kMinQuaternionNorm = 1e-9;
    if (q.norm() < kMinQuaternionNorm) return Status::ParseError(where + "zero quaternion");
    q.normalize();
    if (!poses.empty() && !(v[0] > poses.back().time)) {
      return Status::ParseError(where + "timestamp " + fields[0] +
                                " is not greater than the previous one");
    }
    StampedBasePose p;
    p.time = v[0];
    p.pose = Eigen::Isometry3d::Identity();
    p.pose.linear() = q.toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    poses.push_back(p);
  }
  if (poses.empty()) return Status::ParseError(path + ": trajectory has no poses");
  return poses;
}

}  // namespace vantage

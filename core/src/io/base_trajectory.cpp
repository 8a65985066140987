#include "vantage/io/base_trajectory.h"

#include <algorithm>

#include "vantage/io/bounded_input.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vantage {

StatusOr<std::vector<StampedBasePose>> ReadTumBaseTrajectory(const std::string& path) {
  StatusOr<BoundedLineReader> reader = BoundedLineReader::Open(path, "trajectory file");
  if (!reader.ok()) {
    // kIoError for a missing file, as before the bounded reader.
    if (reader.status().code() == StatusCode::kNotFound) {
      return Status::IoError(reader.status().message());
    }
    return reader.status();
  }
  std::vector<StampedBasePose> poses;
  std::string line;
  while (true) {
    StatusOr<bool> got = reader->Next(&line);
    if (!got.ok()) return got.status();
    if (!*got) break;
    const std::string where = reader->Where();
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
        return Status::ParseError(where + "field " + std::to_string(k + 1) + " " + QuoteField(fields[k]) +
                                  " is not a finite number");
      }
    }
    // Positions beyond this magnitude overflow the planner's squared distances.
    constexpr double kMaxAbsPosition = 1e100;
    for (size_t k = 1; k <= 3; ++k) {
      if (std::abs(v[k]) > kMaxAbsPosition) {
        return Status::ParseError(where + "field " + std::to_string(k + 1) + " " +
                                  QuoteField(fields[k]) +
                                  " is larger in magnitude than the supported 1e100");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    // Divide by the largest component first: ‖q‖² of a component above ~1e154 overflows (and
    // q/‖q‖ would then be the zero quaternion, read as the identity).
    const double largest = std::max({std::abs(v[4]), std::abs(v[5]), std::abs(v[6]), std::abs(v[7])});
    // Quaternion norms below this are treated as zero (no rotation can be recovered).
    constexpr double kMinQuaternionNorm = 1e-9;
    if (!(largest > 0.0)) return Status::ParseError(where + "zero quaternion");
    q.coeffs() /= largest;
    if (largest * q.norm() < kMinQuaternionNorm) return Status::ParseError(where + "zero quaternion");
    q.normalize();
    if (!poses.empty() && !(v[0] > poses.back().time)) {
      return Status::ParseError(where + "timestamp " + QuoteField(fields[0]) +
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

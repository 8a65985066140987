#include "vantage/experiments/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vantage::sim {
namespace {
// Consecutive segments shorter than this are degenerate (a repeated waypoint) [m].
constexpr double kMinSegmentLength = 1e-6;
// Miter joins of nearly reversing segments explode (|offset| / (1 + n1.n2)); reject them.
constexpr double kMinMiterCosine = -0.9;

Eigen::Vector2d LeftNormal(const Eigen::Vector2d& t) {
  return {-t.y(), t.x()};
}
}  // namespace

StatusOr<Polyline> Polyline::Create(std::vector<Eigen::Vector2d> waypoints, bool closed) {
  if (waypoints.size() < 2) return Status::InvalidArgument("trajectory needs >= 2 waypoints");
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    if (!waypoints[i].allFinite())
      return Status::InvalidArgument("trajectory waypoint " + std::to_string(i) + " is not finite");
  Polyline p;
  p.closed_ = closed;
  p.waypoints_ = std::move(waypoints);
  p.vertices_ = p.waypoints_;
  if (closed) p.vertices_.push_back(p.waypoints_.front());
  p.cumulative_.assign(1, 0.0);
  for (std::size_t i = 1; i < p.vertices_.size(); ++i) {
    const double len = (p.vertices_[i] - p.vertices_[i - 1]).norm();
    if (len < kMinSegmentLength) {
      std::ostringstream m;
      m << "trajectory segment " << i - 1 << " has zero length (repeated waypoint"
        << (closed && i + 1 == p.vertices_.size() ? "; do not repeat the first point of a "
                                                    "closed path"
                                                  : "")
        << ")";
      return Status::InvalidArgument(m.str());
    }
    p.cumulative_.push_back(p.cumulative_.back() + len);
  }
  return p;
}

PathSample Polyline::Sample(double s) const {
  if (vertices_.size() < 2) return {};
  s = std::clamp(s, 0.0, Length());
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  int seg = static_cast<int>(it - cumulative_.begin()) - 1;
  seg = std::clamp(seg, 0, static_cast<int>(vertices_.size()) - 2);
  const Eigen::Vector2d& a = vertices_[seg];
  const Eigen::Vector2d& b = vertices_[seg + 1];
  const double len = cumulative_[seg + 1] - cumulative_[seg];
  PathSample out;
  out.segment = seg;
  out.tangent = (b - a) / len;
  out.position = a + (s - cumulative_[seg]) * out.tangent;
  return out;
}

double Polyline::DistanceTo(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < vertices_.size(); ++i) {
    const Eigen::Vector2d ab = vertices_[i + 1] - vertices_[i];
    const double t = std::clamp((p - vertices_[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (vertices_[i] + t * ab - p).norm());
  }
  return best;
}

StatusOr<Polyline> Polyline::Offset(double delta_left) const {
  if (vertices_.size() < 2) return Status::FailedPrecondition("cannot offset an empty path");
  if (!std::isfinite(delta_left)) return Status::InvalidArgument("offset must be finite");
  const std::size_t n_seg = vertices_.size() - 1;
  std::vector<Eigen::Vector2d> normals(n_seg);
  for (std::size_t i = 0; i < n_seg; ++i)
    normals[i] = LeftNormal((vertices_[i + 1] - vertices_[i]).normalized());
  // Waypoint i joins incoming segment i-1 and outgoing segment i (closed: wrap around).
  std::vector<Eigen::Vector2d> out(waypoints_.size());
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const bool has_in = closed_ || i > 0;
    const bool has_out = closed_ || i + 1 < waypoints_.size();
    const Eigen::Vector2d& n_in = normals[has_in ? (i + n_seg - 1) % n_seg : 0];
    const Eigen::Vector2d& n_out = normals[has_out ? i % n_seg : n_seg - 1];
    Eigen::Vector2d shift;
    if (has_in && has_out) {
      const double c = n_in.dot(n_out);
      if (c <= kMinMiterCosine)
        return Status::InvalidArgument("trajectory reverses at waypoint " + std::to_string(i) +
                                       "; cannot offset it");
      shift = delta_left * (n_in + n_out) / (1.0 + c);
    } else {
      shift = delta_left * (has_in ? n_in : n_out);
    }
    out[i] = waypoints_[i] + shift;
  }
  return Create(std::move(out), closed_);
}

}  // namespace vantage::sim

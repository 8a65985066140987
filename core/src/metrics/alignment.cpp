#include "vantage/metrics/alignment.h"

#include <Eigen/SVD>
#include <algorithm>
#include <limits>

namespace vantage {
namespace {

// evo: np.count_nonzero(d > np.finfo(d.dtype).eps) < m - 1 -> degenerate.
constexpr double kSingularValueEpsilon = std::numeric_limits<double>::epsilon();

}  // namespace

Eigen::Matrix4d Sim3::ToMatrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Sim3 operator*(const Sim3& a, const Sim3& b) {
  Sim3 c;
  c.rotation = a.rotation * b.rotation;
  c.scale = a.scale * b.scale;
  c.translation = a.scale * (a.rotation * b.translation) + a.translation;
  return c;
}

Eigen::Isometry3d Sim3::Apply(const Eigen::Isometry3d& pose) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation * pose.linear();
  out.translation() = rotation * (scale * pose.translation()) + translation;
  return out;
}

StatusOr<Sim3> UmeyamaAlignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                bool with_scale) {
  if (source.cols() != target.cols()) {
    return Status::InvalidArgument("Umeyama alignment: point sets differ in size (" +
                                   std::to_string(source.cols()) + " vs " +
                                   std::to_string(target.cols()) + ")");
  }
  if (source.cols() == 0) return Status::InvalidArgument("Umeyama alignment: no points");
  if (!source.allFinite() || !target.allFinite()) {
    return Status::InvalidArgument("Umeyama alignment: non-finite point coordinates");
  }
  const double n = static_cast<double>(source.cols());
  const Eigen::Vector3d mean_x = source.rowwise().sum() / n;
  const Eigen::Vector3d mean_y = target.rowwise().sum() / n;
  const Eigen::Matrix3Xd centred_x = source.colwise() - mean_x;
  const Eigen::Matrix3Xd centred_y = target.colwise() - mean_y;
  const double sigma_x = centred_x.squaredNorm() / n;
  const Eigen::Matrix3d cov_xy = (centred_y * centred_x.transpose()) / n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d& d = svd.singularValues();
  const auto num_nonzero = (d.array() > kSingularValueEpsilon).count();
  if (num_nonzero < 2) {
    return Status::NumericalFailure(
        "Umeyama alignment: degenerate covariance rank (points coincide or are collinear), "
        "alignment is not possible");
  }
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s[2] = -1.0;

  Sim3 result;
  result.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  result.scale = with_scale ? d.dot(s) / sigma_x : 1.0;
  result.translation = mean_y - result.scale * (result.rotation * mean_x);
  return result;
}

bool AlignmentOptions::IsValid(std::string* error) const {
  if (n_to_align != -1 && n_to_align < 1) {
    if (error)
      *error = "n_to_align must be -1 (all poses) or >= 1 (got " + std::to_string(n_to_align) + ")";
    return false;
  }
  if (align_origin && (type == AlignmentType::kSe3 || type == AlignmentType::kSim3)) {
    if (error) *error = "Umeyama alignment (se3/sim3) and origin alignment can't be combined";
    return false;
  }
  return true;
}

StatusOr<Sim3> AlignTrajectory(const StampedTrajectory& ref, const AlignmentOptions& options,
                               StampedTrajectory* est) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("alignment: " + error);
  if (ref.size() != est->size() || ref.empty()) {
    return Status::InvalidArgument(
        "alignment: trajectories must be associated pose by pose "
        "(reference has " +
        std::to_string(ref.size()) + " poses, estimate " + std::to_string(est->size()) + ")");
  }
  Sim3 applied;
  if (options.type != AlignmentType::kNone) {
    const std::size_t n = options.n_to_align == -1
                              ? est->size()
                              : std::min(est->size(), static_cast<std::size_t>(options.n_to_align));
    Eigen::Matrix3Xd source(3, static_cast<Eigen::Index>(n));
    Eigen::Matrix3Xd target(3, static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      source.col(static_cast<Eigen::Index>(i)) = est->poses[i].translation();
      target.col(static_cast<Eigen::Index>(i)) = ref.poses[i].translation();
    }
    const bool with_scale =
        options.type == AlignmentType::kSim3 || options.type == AlignmentType::kScaleOnly;
    StatusOr<Sim3> fit = UmeyamaAlignment(source, target, with_scale);
    if (!fit.ok()) return fit.status();
    if (options.type == AlignmentType::kScaleOnly) {
      applied.scale = fit->scale;  // evo applies only the scale of the fit
    } else {
      applied = *fit;
    }
    for (Eigen::Isometry3d& pose : est->poses) pose = applied.Apply(pose);
  }
  if (options.align_origin) {
    // T_ref,0 · T_est,0⁻¹ (rigid inverse with the transposed rotation block, as evo).
    const Eigen::Isometry3d to_ref_origin = ref.poses.front() * est->poses.front().inverse();
    Sim3 origin;
    origin.rotation = to_ref_origin.linear();
    origin.translation = to_ref_origin.translation();
    for (Eigen::Isometry3d& pose : est->poses) pose = origin.Apply(pose);
    applied = origin * applied;
  }
  return applied;
}

}  // namespace vantage

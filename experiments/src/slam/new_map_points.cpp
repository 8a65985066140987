// LocalMapping::CreateNewMapPoints for RGB-D keypoints, with a projection search standing in
// for the bag-of-words candidate selection of ORBmatcher::SearchForTriangulation.

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "local_mapping.h"

namespace vantage::slam_internal {
namespace {

constexpr int kTriangulationNeighbours = 10;   // CreateNewMapPoints: nn = 10 (not monocular)
constexpr int kThLow = 50;                     // ORBmatcher::TH_LOW
constexpr double kEpipolarChi2 = 3.84;         // CheckDistEpipolarLine: 3.84·σ²
constexpr double kChi2Mono = 5.991;            // reprojection checks in CreateNewMapPoints
constexpr double kChi2Stereo = 7.8;
constexpr double kMinRayCos = 0.9998;          // cosParallaxRays < 0.9998 to triangulate

struct View {
  const KeyframeData* kf = nullptr;
  Eigen::Isometry3d cw = Eigen::Isometry3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
};

// x1ᵀ F12 x2 = 0 for the same point seen in 1 and 2 (pixels, homogeneous).
Eigen::Matrix3d Fundamental(const SlamContext& ctx, const View& v1, const View& v2) {
  const Eigen::Isometry3d t12 = v1.cw * v2.cw.inverse();  // camera 1 ← camera 2
  const Eigen::Vector3d t = t12.translation();
  Eigen::Matrix3d t_hat;
  t_hat << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  Eigen::Matrix3d k;
  k << ctx.model.fx, 0.0, ctx.model.cx, 0.0, ctx.model.fy, ctx.model.cy, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d k_inv = k.inverse();
  return k_inv.transpose() * t_hat * t12.rotation() * k_inv;
}

// The reprojection χ² test of CreateNewMapPoints in one keyframe (σ² of the keypoint level).
bool ReprojectionOk(const SlamContext& ctx, const View& v, const Keypoint& k, const Eigen::Vector3d& x) {
  const Eigen::Vector3d p = v.cw * x;
  if (p.z() <= 0.0) return false;
  const double sigma2 = ctx.scale[k.octave] * ctx.scale[k.octave];
  const double u = ctx.model.fx * p.x() / p.z() + ctx.model.cx;
  const double vv = ctx.model.fy * p.y() / p.z() + ctx.model.cy;
  double e2 = (u - k.pixel.x()) * (u - k.pixel.x()) + (vv - k.pixel.y()) * (vv - k.pixel.y());
  if (!k.has_depth()) return e2 <= kChi2Mono * sigma2;
  const double ur = u - ctx.model.bf / p.z() - k.u_right;
  e2 += ur * ur;
  return e2 <= kChi2Stereo * sigma2;
}

// x3D from a match: linear triangulation with enough ray parallax, else the keypoint depth
// whose stereo parallax is larger (CreateNewMapPoints). False: no reliable point.
bool PointFromMatch(const SlamContext& ctx, const View& v1, const Keypoint& k1, const View& v2,
                    const Keypoint& k2, Eigen::Vector3d* x) {
  const CameraIntrinsics& K = ctx.intrinsics;
  const Eigen::Vector3d xn1((k1.pixel.x() - K.cx) / K.fx, (k1.pixel.y() - K.cy) / K.fy, 1.0);
  const Eigen::Vector3d xn2((k2.pixel.x() - K.cx) / K.fx, (k2.pixel.y() - K.cy) / K.fy, 1.0);
  const Eigen::Vector3d ray1 = v1.cw.rotation().transpose() * xn1;
  const Eigen::Vector3d ray2 = v2.cw.rotation().transpose() * xn2;
  const double cos_rays = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
  const double b = ctx.options.virtual_baseline;
  double cos_stereo1 = cos_rays + 1.0, cos_stereo2 = cos_rays + 1.0;
  if (k1.has_depth()) {
    cos_stereo1 = std::cos(2.0 * std::atan2(b / 2.0, k1.depth));
  } else if (k2.has_depth()) {
    cos_stereo2 = std::cos(2.0 * std::atan2(b / 2.0, k2.depth));
  }
  const double cos_stereo = std::min(cos_stereo1, cos_stereo2);
  if (cos_rays < cos_stereo && cos_rays > 0.0 &&
      (k1.has_depth() || k2.has_depth() || cos_rays < kMinRayCos)) {
    const Eigen::Matrix<double, 3, 4> p1 = v1.cw.matrix().topRows<3>();
    const Eigen::Matrix<double, 3, 4> p2 = v2.cw.matrix().topRows<3>();
    Eigen::Matrix4d a;
    a.row(0) = xn1.x() * p1.row(2) - p1.row(0);
    a.row(1) = xn1.y() * p1.row(2) - p1.row(1);
    a.row(2) = xn2.x() * p2.row(2) - p2.row(0);
    a.row(3) = xn2.y() * p2.row(2) - p2.row(1);
    const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::Matrix4d>(a, Eigen::ComputeFullV).matrixV().col(3);
    if (h.w() == 0.0) return false;
    *x = h.head<3>() / h.w();
  } else if (k1.has_depth() && cos_stereo1 < cos_stereo2) {
    *x = v1.cw.inverse() * K.Unproject(k1.pixel, k1.depth);
  } else if (k2.has_depth() && cos_stereo2 < cos_stereo1) {
    *x = v2.cw.inverse() * K.Unproject(k2.pixel, k2.depth);
  } else {
    return false;
  }
  return x->allFinite();
}

// Candidates in keyframe 2 for keypoint k1 (with depth) of keyframe 1: unmatched keypoints
// within the motion-search radius of its depth-predicted projection. Best by descriptor
// (< TH_LOW) among those near the epipolar line. Returns -1 if none.
int FindMatch(const SlamContext& ctx, const View& v1, const Keypoint& k1, const View& v2,
              const FeatureGrid& grid2, const std::vector<char>& taken2, const Eigen::Matrix3d& f12,
              std::vector<int>* area) {
  const Eigen::Vector3d x = v1.cw.inverse() * ctx.intrinsics.Unproject(k1.pixel, k1.depth);
  const Eigen::Vector3d p2 = v2.cw * x;
  if (p2.z() <= 0.0) return -1;
  const Eigen::Vector2d uv = ctx.intrinsics.Project(p2);
  grid2.FeaturesInArea(uv.x(), uv.y(), ctx.options.motion_search_radius * ctx.scale[k1.octave], -1, -1, area);
  const Eigen::Vector3d line = f12.transpose() * Eigen::Vector3d(k1.pixel.x(), k1.pixel.y(), 1.0);
  const double den = line.x() * line.x() + line.y() * line.y();
  if (den == 0.0) return -1;
  int best = -1;
  int best_distance = kThLow;
  for (int idx : *area) {
    if (taken2[idx] || v2.kf->points[idx] != kNoPoint) continue;
    const Keypoint& k2 = v2.kf->keypoints[idx];
    const int d = HammingDistance(k1.descriptor, k2.descriptor);
    if (d > kThLow || d > best_distance) continue;
    const double num = line.dot(Eigen::Vector3d(k2.pixel.x(), k2.pixel.y(), 1.0));
    if (num * num / den >= kEpipolarChi2 * ctx.scale[k2.octave] * ctx.scale[k2.octave]) continue;
    best = idx;
    best_distance = d;
  }
  return best;
}

}  // namespace

int CreateNewMapPoints(const SlamContext& ctx, SlamMap* map, int keyframe,
                       std::vector<MapPointId>* recent) {
  auto& kfs = map->keyframes();
  View v1{&kfs[keyframe], kfs[keyframe].pose.CameraFromWorld(), kfs[keyframe].pose.Center()};
  const double ratio_factor = 1.5 * ctx.options.pyramid.scale_factor;
  const std::vector<int> neighbours(
      kfs[keyframe].ordered_neighbours.begin(),
      kfs[keyframe].ordered_neighbours.begin() +
          std::min<std::size_t>(kfs[keyframe].ordered_neighbours.size(), kTriangulationNeighbours));
  std::vector<int> area;
  int created = 0;
  for (int n : neighbours) {
    View v2{&kfs[n], kfs[n].pose.CameraFromWorld(), kfs[n].pose.Center()};
    if ((v2.center - v1.center).norm() < ctx.options.virtual_baseline) continue;  // baseline < mb
    std::vector<Eigen::Vector2d> pixels;
    std::vector<int> octaves;
    for (const Keypoint& k : v2.kf->keypoints) {
      pixels.push_back(k.pixel);
      octaves.push_back(k.octave);
    }
    FeatureGrid grid2;
    grid2.Build(ctx.intrinsics.width, ctx.intrinsics.height, pixels, octaves);
    std::vector<char> taken2(pixels.size(), 0);
    const Eigen::Matrix3d f12 = Fundamental(ctx, v1, v2);
    for (std::size_t i1 = 0; i1 < v1.kf->keypoints.size(); ++i1) {
      const Keypoint& k1 = v1.kf->keypoints[i1];
      if (v1.kf->points[i1] != kNoPoint || !k1.has_depth()) continue;
      const int i2 = FindMatch(ctx, v1, k1, v2, grid2, taken2, f12, &area);
      if (i2 < 0) continue;
      const Keypoint& k2 = v2.kf->keypoints[i2];
      Eigen::Vector3d x;
      if (!PointFromMatch(ctx, v1, k1, v2, k2, &x)) continue;
      if (!ReprojectionOk(ctx, v1, k1, x) || !ReprojectionOk(ctx, v2, k2, x)) continue;
      // Scale consistency: distance ratio vs octave ratio within 1.5·scaleFactor.
      const double dist1 = (x - v1.center).norm(), dist2 = (x - v2.center).norm();
      if (dist1 == 0.0 || dist2 == 0.0) continue;
      const double ratio_dist = dist2 / dist1;
      const double ratio_octave = ctx.scale[k1.octave] / ctx.scale[k2.octave];
      if (ratio_dist * ratio_factor < ratio_octave || ratio_dist > ratio_octave * ratio_factor) continue;
      const MapPointId id = map->AddPoint(x, keyframe, static_cast<int>(i1));
      map->AddObservation(id, n, i2);
      map->ComputeDistinctiveDescriptor(id);
      map->UpdateNormalAndDepth(id);
      taken2[i2] = 1;
      recent->push_back(id);
      ++created;
    }
  }
  return created;
}

}  // namespace vantage::slam_internal

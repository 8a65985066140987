#include "tracking.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace vantage::slam_internal {
namespace {

constexpr int kMaxDescriptorDistance = 256;  // bits of a Descriptor

bool InImage(const CameraIntrinsics& k, const Eigen::Vector2d& uv) {
  return uv.x() >= 0.0 && uv.x() < k.width && uv.y() >= 0.0 && uv.y() < k.height;
}

}  // namespace

int SearchByProjectionFromLastFrame(const SlamContext& ctx, const SlamMap& map,
                                    const TrackedFrame& last, TrackedFrame* cur, double th) {
  const Eigen::Isometry3d camera_from_world = cur->pose.CameraFromWorld();
  // Current camera centre in the last camera's frame: moving forward (backward) by more than
  // the baseline makes points look bigger (smaller), so only coarser (finer) levels qualify.
  const Eigen::Vector3d t_lc = last.pose.CameraFromWorld() * cur->pose.Center();
  const double b = ctx.options.virtual_baseline;
  const bool forward = t_lc.z() > b;
  const bool backward = -t_lc.z() > b;
  const int th_high = ctx.options.descriptor_max_distance;
  std::vector<int> area;
  int matches = 0;
  for (std::size_t i = 0; i < last.keypoints.size(); ++i) {
    if (last.points[i] == kNoPoint || last.outlier[i]) continue;
    const auto it = map.points().find(last.points[i]);
    if (it == map.points().end()) continue;
    const MapPointData& point = it->second;
    const Eigen::Vector3d p_c = camera_from_world * point.position;
    if (p_c.z() <= 0.0) continue;
    const Eigen::Vector2d uv = ctx.intrinsics.Project(p_c);
    if (!InImage(ctx.intrinsics, uv)) continue;
    const int last_octave = std::clamp(last.keypoints[i].octave, 0, ctx.levels() - 1);
    const double radius = th * ctx.scale[last_octave];
    if (forward) {
      cur->grid.FeaturesInArea(uv.x(), uv.y(), radius, last_octave, -1, &area);
    } else if (backward) {
      cur->grid.FeaturesInArea(uv.x(), uv.y(), radius, 0, last_octave, &area);
    } else {
      cur->grid.FeaturesInArea(uv.x(), uv.y(), radius, last_octave - 1, last_octave + 1, &area);
    }
    const double u_right = uv.x() - ctx.model.bf / p_c.z();
    int best_distance = kMaxDescriptorDistance;
    int best = -1;
    for (int idx : area) {
      if (cur->points[idx] != kNoPoint) continue;
      const Keypoint& k = cur->keypoints[idx];
      if (k.has_depth() && std::abs(u_right - k.u_right) > radius) continue;
      const int distance = HammingDistance(point.descriptor, k.descriptor);
      if (distance < best_distance) {
        best_distance = distance;
        best = idx;
      }
    }
    if (best >= 0 && best_distance <= th_high) {
      cur->points[best] = last.points[i];
      ++matches;
    }
  }
  return matches;
}

namespace {

// Relative cost decrease below which the pose iterations stop early (at 1e-10 the pose has
// converged far below the pixel noise; g2o would run the remaining iterations for nothing).
constexpr double kConvergedDecrease = 1e-10;

struct PoseEdge {
  int keypoint = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Measurement z;
  double chi2_gate = 0.0;   // chi2Mono / chi2Stereo
  double huber2 = 0.0;      // δ² of the Huber kernel (deltaMono² / deltaStereo²)
};

// g2o's RobustKernelHuber ρ(e²) and its weight ρ'(e²).
double HuberCost(double e2, double delta2) {
  return e2 <= delta2 ? e2 : 2.0 * std::sqrt(delta2 * e2) - delta2;
}
double HuberWeight(double e2, double delta2) {
  return e2 <= delta2 ? 1.0 : std::sqrt(delta2 / e2);
}

double SquaredError(const SlamContext& ctx, const PoseEdge& e, const Eigen::Isometry3d& cw) {
  const Eigen::Vector3d p_c = cw * e.p_w;
  double r[3] = {0.0, 0.0, 0.0};
  if (e.z.has_right) {
    ResidualAndCameraJacobian<3>(ctx.model, e.z, p_c, r, nullptr);
  } else {
    ResidualAndCameraJacobian<2>(ctx.model, e.z, p_c, r, nullptr);
  }
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

template <int kRows>
void Accumulate(const SlamContext& ctx, const PoseEdge& e, const Eigen::Isometry3d& cw, bool robust,
                Eigen::Matrix<double, 6, 6>* h, Eigen::Matrix<double, 6, 1>* g) {
  Eigen::Matrix<double, kRows, 1> r;
  Eigen::Matrix<double, kRows, 6> j;
  ResidualAndPoseJacobian<kRows>(ctx.model, e.z, cw * e.p_w, r.data(), &j);
  const double w = robust ? HuberWeight(r.squaredNorm(), e.huber2) : 1.0;
  h->noalias() += w * j.transpose() * j;
  g->noalias() += w * j.transpose() * r;
}

double Cost(const SlamContext& ctx, const std::vector<PoseEdge>& edges, const std::vector<char>& excluded,
            const Eigen::Isometry3d& cw, bool robust) {
  double cost = 0.0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (excluded[i]) continue;
    const double e2 = SquaredError(ctx, edges[i], cw);
    cost += robust ? HuberCost(e2, edges[i].huber2) : e2;
  }
  return cost;
}

// Levenberg–Marquardt over T_cw with the left update T ← (Exp(ω), v)·T, as g2o's
// OptimizationAlgorithmLevenberg does for a VertexSE3Expmap (initial λ = 1e-5·max diag H,
// λ shrunk on success, grown on failure; every trial counts as an iteration).
void OptimizePose(const SlamContext& ctx, const std::vector<PoseEdge>& edges,
                  const std::vector<char>& excluded, bool robust, int iterations,
                  Eigen::Isometry3d* cw) {
  double cost = Cost(ctx, edges, excluded, *cw, robust);
  double lambda = -1.0;
  double grow = 2.0;
  bool relinearise = true;
  Eigen::Matrix<double, 6, 6> h;
  Eigen::Matrix<double, 6, 1> g;
  for (int it = 0; it < iterations; ++it) {
    if (relinearise) {
      h.setZero();
      g.setZero();
      for (std::size_t i = 0; i < edges.size(); ++i) {
        if (excluded[i]) continue;
        if (edges[i].z.has_right) {
          Accumulate<3>(ctx, edges[i], *cw, robust, &h, &g);
        } else {
          Accumulate<2>(ctx, edges[i], *cw, robust, &h, &g);
        }
      }
      relinearise = false;
    }
    if (lambda < 0.0) lambda = 1e-5 * h.diagonal().maxCoeff();
    const Eigen::Matrix<double, 6, 1> delta =
        -(h + lambda * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(g);
    if (!delta.allFinite()) return;
    Eigen::Isometry3d update = Eigen::Isometry3d::Identity();
    const double angle = delta.head<3>().norm();
    if (angle > 0.0) update.linear() = Eigen::AngleAxisd(angle, delta.head<3>() / angle).toRotationMatrix();
    update.translation() = delta.tail<3>();
    const Eigen::Isometry3d trial = update * *cw;
    const double trial_cost = Cost(ctx, edges, excluded, trial, robust);
    if (std::isfinite(trial_cost) && trial_cost < cost) {
      const bool converged = cost - trial_cost <= kConvergedDecrease * cost;
      *cw = trial;
      cost = trial_cost;
      lambda = std::max(lambda / 3.0, 1e-12);
      grow = 2.0;
      relinearise = true;
      if (converged) return;  // further iterations would not change the pose materially
    } else {
      lambda *= grow;
      grow *= 2.0;
    }
  }
}

}  // namespace

int PoseOptimization(const SlamContext& ctx, const SlamMap& map, TrackedFrame* cur) {
  const SlamOptions& o = ctx.options;
  std::vector<PoseEdge> edges;
  for (std::size_t i = 0; i < cur->keypoints.size(); ++i) {
    cur->outlier[i] = 0;
    if (cur->points[i] == kNoPoint) continue;
    const auto it = map.points().find(cur->points[i]);
    if (it == map.points().end()) continue;
    PoseEdge e;
    e.keypoint = static_cast<int>(i);
    e.p_w = it->second.position;
    e.z = MakeMeasurement(ctx, cur->keypoints[i]);
    e.chi2_gate = e.z.has_right ? o.chi2_rgbd : o.chi2_mono;
    e.huber2 = e.chi2_gate;  // delta = sqrt(chi2 gate)
    edges.push_back(e);
  }
  if (edges.size() < 3) return 0;  // nInitialCorrespondences < 3

  const Eigen::Isometry3d initial = cur->pose.CameraFromWorld();
  std::vector<char> outlier(edges.size(), 0);
  int bad = 0;
  for (int round = 0; round < o.tracking_rounds; ++round) {
    if (static_cast<int>(edges.size()) - std::count(outlier.begin(), outlier.end(), 1) < 3) break;
    Eigen::Isometry3d cw = initial;  // every round restarts from the initial estimate
    OptimizePose(ctx, edges, outlier, round < o.tracking_robust_rounds, o.tracking_iterations, &cw);
    const PoseBlock trial = PoseBlock::FromCameraFromWorld(cw);
    if (!trial.AllFinite()) break;
    cur->pose = trial;
    bad = 0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      outlier[e] = SquaredError(ctx, edges[e], cw) > edges[e].chi2_gate;
      bad += outlier[e];
    }
    if (edges.size() < 10) break;  // optimizer.edges().size() < 10
  }
  for (std::size_t e = 0; e < edges.size(); ++e) cur->outlier[edges[e].keypoint] = outlier[e];
  return static_cast<int>(edges.size()) - bad;
}

// Calls f for the map point of every current match; matches whose point was culled meanwhile
// are dropped (set to kNoPoint).
template <typename F>
void ForEachMatchedPoint(SlamMap* map, TrackedFrame* cur, F&& f) {
  for (MapPointId& id : cur->points) {
    if (id == kNoPoint) continue;
    const auto it = map->points().find(id);
    if (it == map->points().end()) {
      id = kNoPoint;
      continue;
    }
    f(it->second);
  }
}

void UpdateLocalMap(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur, std::int64_t stamp,
                    LocalMap* local) {
  const SlamOptions& o = ctx.options;
  auto& keyframes = map->keyframes();
  // UpdateLocalKeyFrames: every keyframe observing a current match, voted by matches.
  std::map<int, int> votes;
  ForEachMatchedPoint(map, cur, [&](MapPointData& point) {
    for (const auto& [kf, keypoint] : point.observations) ++votes[kf];
  });
  local->keyframes.clear();
  local->points.clear();
  local->reference_keyframe = -1;
  int best_votes = 0;
  for (const auto& [kf, n] : votes) {
    local->keyframes.push_back(kf);
    keyframes[kf].local_for_frame = stamp;
    if (n > best_votes) {
      best_votes = n;
      local->reference_keyframe = kf;
    }
  }
  // Plus, for each of those, one not-yet-included best covisible neighbour, child, parent.
  const std::size_t direct = local->keyframes.size();
  auto take_first = [&](const std::vector<int>& candidates) {
    for (int k : candidates) {
      if (keyframes[k].local_for_frame == stamp) continue;
      keyframes[k].local_for_frame = stamp;
      local->keyframes.push_back(k);
      return;
    }
  };
  for (std::size_t i = 0; i < direct; ++i) {
    if (static_cast<int>(local->keyframes.size()) > o.local_map_max_keyframes) break;
    const KeyframeData& kf = keyframes[local->keyframes[i]];
    const std::size_t n = std::min<std::size_t>(kf.ordered_neighbours.size(),
                                                static_cast<std::size_t>(o.local_map_neighbours));
    take_first(std::vector<int>(kf.ordered_neighbours.begin(), kf.ordered_neighbours.begin() + n));
    take_first(kf.children);
    if (kf.parent >= 0) take_first({kf.parent});
  }
  if (local->reference_keyframe >= 0) cur->reference_keyframe = local->reference_keyframe;
  // UpdateLocalPoints: all points of the local keyframes, once.
  for (int kf : local->keyframes) {
    for (MapPointId id : keyframes[kf].points) {
      if (id == kNoPoint) continue;
      MapPointData& p = map->points().at(id);
      if (p.local_for_frame == stamp) continue;
      p.local_for_frame = stamp;
      local->points.push_back(id);
    }
  }
}

namespace {

struct InView {
  MapPointId id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double u_right = 0.0;  // mTrackProjXR
  int level = 0;         // mTrackScaleLevel
  double view_cos = 0.0;  // mTrackViewCos
};

// Frame::isInFrustum(pMP, viewingCosLimit).
bool IsInFrustum(const SlamContext& ctx, const MapPointData& p, const Eigen::Isometry3d& cw,
                 const Eigen::Vector3d& center, InView* out) {
  const Eigen::Vector3d p_c = cw * p.position;
  if (p_c.z() < 0.0) return false;
  const Eigen::Vector2d uv = ctx.intrinsics.Project(p_c);
  if (!InImage(ctx.intrinsics, uv)) return false;
  const Eigen::Vector3d po = p.position - center;
  const double distance = po.norm();
  if (distance < 0.8 * p.min_distance || distance > 1.2 * p.max_distance) return false;
  const double view_cos = po.dot(p.normal) / distance;
  if (view_cos < ctx.options.view_cos_limit) return false;
  out->uv = uv;
  out->u_right = uv.x() - ctx.model.bf / p_c.z();
  out->level = p.PredictScale(distance, ctx);
  out->view_cos = view_cos;
  return true;
}

}  // namespace

int SearchLocalPoints(const SlamContext& ctx, SlamMap* map, const LocalMap& local,
                      TrackedFrame* cur, std::int64_t stamp) {
  const SlamOptions& o = ctx.options;
  // Points already matched are visible and not searched again.
  ForEachMatchedPoint(map, cur, [&](MapPointData& point) {
    ++point.visible;
    point.seen_in_frame = stamp;
  });
  const Eigen::Isometry3d cw = cur->pose.CameraFromWorld();
  const Eigen::Vector3d center = cur->pose.Center();
  std::vector<InView> in_view;
  for (MapPointId id : local.points) {
    MapPointData& p = map->points().at(id);
    if (p.seen_in_frame == stamp) continue;
    InView v;
    v.id = id;
    if (!IsInFrustum(ctx, p, cw, center, &v)) continue;
    ++p.visible;
    in_view.push_back(v);
  }
  std::vector<int> area;
  int matches = 0;
  for (const InView& v : in_view) {
    const MapPointData& p = map->points().at(v.id);
    // ORBmatcher::RadiusByViewingCos, times th (3 for RGB-D) and the level's scale.
    const double r = (v.view_cos > 0.998 ? 2.5 : 4.0) * o.local_search_radius *
                     ctx.scale[v.level];
    cur->grid.FeaturesInArea(v.uv.x(), v.uv.y(), r, v.level - 1, v.level, &area);
    int best = kMaxDescriptorDistance, second = kMaxDescriptorDistance;
    int best_level = -1, second_level = -1, best_idx = -1;
    for (int idx : area) {
      if (cur->points[idx] != kNoPoint) continue;
      const Keypoint& k = cur->keypoints[idx];
      if (k.has_depth() && std::abs(v.u_right - k.u_right) > r) continue;
      const int d = HammingDistance(p.descriptor, k.descriptor);
      if (d < best) {
        second = best;
        second_level = best_level;
        best = d;
        best_level = k.octave;
        best_idx = idx;
      } else if (d < second) {
        second = d;
        second_level = k.octave;
      }
    }
    if (best_idx < 0 || best > o.descriptor_max_distance) continue;
    if (best_level == second_level && best > o.nn_ratio * second) continue;  // ambiguous
    cur->points[best_idx] = v.id;
    ++matches;
  }
  return matches;
}

}  // namespace vantage::slam_internal

#include "tracking.h"

#include <ceres/ceres.h>

#include <algorithm>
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

ceres::Solver::Options TrackingSolverOptions(int iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = iterations;
  options.num_threads = 1;  // determinism
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

struct PoseEdge {
  int keypoint = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Measurement z;
  std::unique_ptr<ceres::CostFunction> cost;
};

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
    if (e.z.has_right) {
      e.cost = std::make_unique<TrackingCost<3>>(ctx.model, e.z, e.p_w);
    } else {
      e.cost = std::make_unique<TrackingCost<2>>(ctx.model, e.z, e.p_w);
    }
    edges.push_back(std::move(e));
  }
  if (edges.size() < 3) return 0;  // nInitialCorrespondences < 3

  ceres::HuberLoss huber_mono(std::sqrt(o.chi2_mono));  // deltaMono = sqrt(5.991)
  ceres::HuberLoss huber_rgbd(std::sqrt(o.chi2_rgbd));  // deltaStereo = sqrt(7.815)
  ceres::EigenQuaternionManifold manifold;
  const PoseBlock initial = cur->pose;
  std::vector<char> outlier(edges.size(), 0);
  int bad = 0;
  for (int round = 0; round < o.tracking_rounds; ++round) {
    PoseBlock trial = initial;  // every round restarts from the initial estimate
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    problem.AddParameterBlock(trial.q, 4, &manifold);
    problem.AddParameterBlock(trial.t, 3);
    const bool robust = round < o.tracking_robust_rounds;
    int used = 0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (outlier[e]) continue;
      ceres::LossFunction* loss =
          robust ? (edges[e].z.has_right ? static_cast<ceres::LossFunction*>(&huber_rgbd)
                                         : &huber_mono)
                 : nullptr;
      problem.AddResidualBlock(edges[e].cost.get(), loss, trial.q, trial.t);
      ++used;
    }
    if (used < 3) break;  // nothing left to estimate a pose from
    ceres::Solver::Summary summary;
    ceres::Solve(TrackingSolverOptions(o.tracking_iterations), &problem, &summary);
    if (!summary.IsSolutionUsable() || !trial.AllFinite()) break;
    cur->pose = trial;
    bad = 0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double chi2 = SquaredWhitenedError(ctx.model, edges[e].z, trial.q, trial.t, edges[e].p_w);
      outlier[e] = chi2 > (edges[e].z.has_right ? o.chi2_rgbd : o.chi2_mono);
      bad += outlier[e];
    }
    if (edges.size() < 10) break;  // optimizer.edges().size() < 10
  }
  for (std::size_t e = 0; e < edges.size(); ++e) cur->outlier[edges[e].keypoint] = outlier[e];
  return static_cast<int>(edges.size()) - bad;
}

void UpdateLocalMap(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur, std::int64_t stamp,
                    LocalMap* local) {
  const SlamOptions& o = ctx.options;
  auto& keyframes = map->keyframes();
  // UpdateLocalKeyFrames: every keyframe observing a current match, voted by matches.
  std::map<int, int> votes;
  for (MapPointId& id : cur->points) {
    if (id == kNoPoint) continue;
    const auto it = map->points().find(id);
    if (it == map->points().end()) {
      id = kNoPoint;
      continue;
    }
    for (const auto& [kf, keypoint] : it->second.observations) ++votes[kf];
  }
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
  for (MapPointId& id : cur->points) {
    if (id == kNoPoint) continue;
    const auto it = map->points().find(id);
    if (it == map->points().end()) {
      id = kNoPoint;
      continue;
    }
    ++it->second.visible;
    it->second.seen_in_frame = stamp;
  }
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

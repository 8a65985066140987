// Optimizer::LocalBundleAdjustment with Ceres (SPARSE_SCHUR, points eliminated first).

#include <ceres/ceres.h>

#include <algorithm>
#include <memory>

#include "local_mapping.h"

namespace vantage::slam_internal {
namespace {

struct BaEdge {
  int keyframe = 0;  // index into BaProblem::keyframes
  int point = 0;     // index into BaProblem::points
  Measurement z;
  bool excluded = false;
  std::unique_ptr<ceres::CostFunction> cost;
};

struct BaProblem {
  std::vector<int> keyframes;  // local first, then fixed
  int num_local = 0;
  std::vector<char> fixed;
  std::vector<PoseBlock> poses;
  std::vector<MapPointId> point_ids;
  std::vector<Eigen::Vector3d> positions;
  std::vector<BaEdge> edges;
  std::vector<std::pair<MapPointId, int>> riders;  // single-observer points, their keyframe
};

void AddPointsAndEdges(const SlamContext& ctx, const SlamMap& map, const std::set<MapPointId>& points,
                       BaProblem* out);

// Local keyframes: `keyframe` and its best covisible ones (capped); local points: all they
// observe; fixed keyframes: others observing local points, most observations first (capped).
BaProblem SelectProblem(const SlamContext& ctx, const SlamMap& map, int keyframe) {
  const SlamOptions& o = ctx.options;
  const auto& kfs = map.keyframes();
  BaProblem ba;
  ba.keyframes.push_back(keyframe);
  for (int n : kfs[keyframe].ordered_neighbours) {
    if (static_cast<int>(ba.keyframes.size()) >= o.ba_max_local_keyframes) break;
    ba.keyframes.push_back(n);
  }
  ba.num_local = static_cast<int>(ba.keyframes.size());
  const std::set<int> local(ba.keyframes.begin(), ba.keyframes.end());
  std::set<MapPointId> points;
  for (int k : ba.keyframes) {
    for (MapPointId id : kfs[k].points) {
      if (id != kNoPoint && map.points().count(id) != 0) points.insert(id);
    }
  }
  std::map<int, int> fixed_votes;
  for (MapPointId id : points) {
    for (const auto& [k, keypoint] : map.points().at(id).observations) {
      if (local.count(k) == 0) ++fixed_votes[k];
    }
  }
  std::vector<std::pair<int, int>> fixed(fixed_votes.begin(), fixed_votes.end());
  std::sort(fixed.begin(), fixed.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  if (static_cast<int>(fixed.size()) > o.ba_max_fixed_keyframes) fixed.resize(o.ba_max_fixed_keyframes);
  for (const auto& [k, votes] : fixed) ba.keyframes.push_back(k);
  ba.fixed.assign(ba.keyframes.size(), 0);
  bool any_fixed = false;
  for (std::size_t j = 0; j < ba.keyframes.size(); ++j) {
    // Keyframe 0 is always fixed (vSE3->setFixed(pKFi->mnId == 0)), as are the outer ones.
    ba.fixed[j] = static_cast<int>(j) >= ba.num_local || ba.keyframes[j] == 0;
    any_fixed = any_fixed || ba.fixed[j];
    ba.poses.push_back(kfs[ba.keyframes[j]].pose);
  }
  if (!any_fixed) {  // the gauge: hold the oldest local keyframe
    const auto oldest = std::min_element(ba.keyframes.begin(), ba.keyframes.end());
    ba.fixed[oldest - ba.keyframes.begin()] = 1;
  }
  AddPointsAndEdges(ctx, map, points, &ba);
  return ba;
}

// The points observed by at least two problem keyframes, and their edges.
void AddPointsAndEdges(const SlamContext& ctx, const SlamMap& map, const std::set<MapPointId>& points,
                       BaProblem* out) {
  BaProblem& ba = *out;
  const auto& kfs = map.keyframes();
  // A point seen by one problem keyframe only is fitted exactly by its own 2 or 3 residual
  // rows (3 unknowns) and carries no information on any pose: leaving it out changes neither
  // the optimum nor the outlier tests, only the cost.
  const std::set<int> in_problem(ba.keyframes.begin(), ba.keyframes.end());
  std::map<MapPointId, int> slot;
  std::map<int, int> problem_index;  // keyframe id → index in ba.keyframes
  for (std::size_t j = 0; j < ba.keyframes.size(); ++j) problem_index[ba.keyframes[j]] = static_cast<int>(j);
  for (MapPointId id : points) {
    int observers = 0;
    int observer = -1;
    for (const auto& [k, keypoint] : map.points().at(id).observations) {
      if (in_problem.count(k) == 0) continue;
      ++observers;
      observer = problem_index.at(k);
    }
    if (observers < 2) {
      // It follows its keyframe rigidly instead (the optimum of its own residual).
      if (observers == 1 && !ba.fixed[observer]) ba.riders.emplace_back(id, observer);
      continue;
    }
    slot[id] = static_cast<int>(ba.point_ids.size());
    ba.point_ids.push_back(id);
    ba.positions.push_back(map.points().at(id).position);
  }
  for (std::size_t j = 0; j < ba.keyframes.size(); ++j) {
    const KeyframeData& kf = kfs[ba.keyframes[j]];
    for (std::size_t i = 0; i < kf.points.size(); ++i) {
      const auto it = slot.find(kf.points[i]);
      if (it == slot.end()) continue;
      BaEdge e;
      e.keyframe = static_cast<int>(j);
      e.point = it->second;
      e.z = MakeMeasurement(ctx, kf.keypoints[i]);
      if (e.z.has_right) {
        e.cost = std::make_unique<BundleCost<3>>(ctx.model, e.z);
      } else {
        e.cost = std::make_unique<BundleCost<2>>(ctx.model, e.z);
      }
      ba.edges.push_back(std::move(e));
    }
  }
}

// One optimisation stage over the non-excluded edges; false if the solution is unusable.
bool SolveStage(const SlamContext& ctx, BaProblem* ba, int iterations, bool robust) {
  ceres::HuberLoss huber_mono(std::sqrt(ctx.options.chi2_mono));
  ceres::HuberLoss huber_rgbd(std::sqrt(ctx.options.chi2_rgbd));
  ceres::EigenQuaternionManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (Eigen::Vector3d& p : ba->positions) {
    problem.AddParameterBlock(p.data(), 3);
    ordering->AddElementToGroup(p.data(), 0);  // eliminated first (Schur)
  }
  for (std::size_t j = 0; j < ba->poses.size(); ++j) {
    PoseBlock& pose = ba->poses[j];
    problem.AddParameterBlock(pose.q, 4, &manifold);
    problem.AddParameterBlock(pose.t, 3);
    ordering->AddElementToGroup(pose.q, 1);
    ordering->AddElementToGroup(pose.t, 1);
    if (ba->fixed[j]) {
      problem.SetParameterBlockConstant(pose.q);
      problem.SetParameterBlockConstant(pose.t);
    }
  }
  int used = 0;
  for (BaEdge& e : ba->edges) {
    if (e.excluded) continue;
    ceres::LossFunction* loss = nullptr;
    if (robust) loss = e.z.has_right ? &huber_rgbd : static_cast<ceres::LossFunction*>(&huber_mono);
    PoseBlock& pose = ba->poses[e.keyframe];
    problem.AddResidualBlock(e.cost.get(), loss, pose.q, pose.t, ba->positions[e.point].data());
    ++used;
  }
  if (used == 0 || iterations == 0) return true;
  ceres::Solver::Options options;
  // Schur complement with the points eliminated, as before; the reduced camera system has at
  // most (ba_max_local_keyframes + ba_max_fixed_keyframes)·6 rows, for which the dense
  // factorisation is faster than SuiteSparse (measured: see docs/slam.md).
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.linear_solver_ordering = ordering;
  options.max_num_iterations = iterations;
  options.num_threads = 1;  // determinism
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  bool usable = summary.IsSolutionUsable();
  for (const PoseBlock& p : ba->poses) usable = usable && p.AllFinite();
  for (const Eigen::Vector3d& p : ba->positions) usable = usable && p.allFinite();
  return usable;
}

// χ² above the gate or the point behind the camera (e->chi2() > th || !isDepthPositive()).
bool IsOutlier(const SlamContext& ctx, const BaProblem& ba, const BaEdge& e) {
  const PoseBlock& pose = ba.poses[e.keyframe];
  const Eigen::Vector3d& p = ba.positions[e.point];
  const double gate = e.z.has_right ? ctx.options.chi2_rgbd : ctx.options.chi2_mono;
  return PredictedDepth(pose.q, pose.t, p) <= 0.0 ||
         SquaredWhitenedError(ctx.model, e.z, pose.q, pose.t, p) > gate;
}

}  // namespace

int LocalBundleAdjustment(const SlamContext& ctx, SlamMap* map, int keyframe) {
  BaProblem ba = SelectProblem(ctx, *map, keyframe);
  if (ba.edges.empty()) return 0;
  const std::vector<PoseBlock> initial_poses = ba.poses;
  const std::vector<Eigen::Vector3d> initial_positions = ba.positions;
  if (!SolveStage(ctx, &ba, ctx.options.ba_iterations, /*robust=*/true)) return 0;
  // bDoMore: exclude outliers, optimise again without the robust kernel.
  for (BaEdge& e : ba.edges) e.excluded = IsOutlier(ctx, ba, e);
  if (!SolveStage(ctx, &ba, ctx.options.ba_refine_iterations, /*robust=*/false)) {
    ba.poses = initial_poses;  // keep the pre-BA estimate; the next keyframe retries
    ba.positions = initial_positions;
    return 0;
  }
  std::vector<std::pair<MapPointId, int>> rejected;  // (point, keyframe id)
  for (const BaEdge& e : ba.edges) {
    if (IsOutlier(ctx, ba, e)) rejected.emplace_back(ba.point_ids[e.point], ba.keyframes[e.keyframe]);
  }
  auto& kfs = map->keyframes();
  for (int j = 0; j < ba.num_local; ++j) {
    if (!ba.fixed[j]) kfs[ba.keyframes[j]].pose = ba.poses[j];
  }
  int moved = 0;
  for (std::size_t s = 0; s < ba.point_ids.size(); ++s) moved += map->MovePoint(ba.point_ids[s], ba.positions[s]);
  for (const auto& [id, j] : ba.riders) {
    const Eigen::Isometry3d motion = ba.poses[j].WorldFromCamera() * initial_poses[j].CameraFromWorld();
    moved += map->MovePoint(id, motion * map->points().at(id).position);
  }
  for (const auto& [id, kf] : rejected) map->EraseObservation(id, kf);
  for (MapPointId id : ba.point_ids) {
    if (map->points().count(id) != 0) map->UpdateNormalAndDepth(id);
  }
  for (const auto& [id, j] : ba.riders) {
    if (map->points().count(id) != 0) map->UpdateNormalAndDepth(id);
  }
  return moved;
}

}  // namespace vantage::slam_internal

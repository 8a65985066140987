#include "vantage/experiments/slam/rgbd_slam.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "rgbd_residual.h"

namespace vantage {
namespace {

using slam_internal::BundleCost;
using slam_internal::Measurement;
using slam_internal::PinholeModel;
using slam_internal::SquaredWhitenedError;
using slam_internal::TrackingCost;

// Camera←world pose as Ceres parameter blocks: q in Eigen order (x, y, z, w), t.
struct PoseBlock {
  double q[4] = {0.0, 0.0, 0.0, 1.0};
  double t[3] = {0.0, 0.0, 0.0};

  static PoseBlock FromWorldFromCamera(const Eigen::Isometry3d& world_from_camera) {
    const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
    Eigen::Quaterniond q(camera_from_world.rotation());
    q.normalize();
    PoseBlock block;
    Eigen::Map<Eigen::Quaterniond>(block.q) = q;
    Eigen::Map<Eigen::Vector3d>(block.t) = camera_from_world.translation();
    return block;
  }
  Eigen::Isometry3d WorldFromCamera() const {
    Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
    camera_from_world.linear() = Eigen::Map<const Eigen::Quaterniond>(q).normalized().matrix();
    camera_from_world.translation() = Eigen::Map<const Eigen::Vector3d>(t);
    return camera_from_world.inverse();
  }
  bool AllFinite() const {
    return std::all_of(std::begin(q), std::end(q), [](double v) { return std::isfinite(v); }) &&
           std::all_of(std::begin(t), std::end(t), [](double v) { return std::isfinite(v); });
  }
};

double RotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

struct KeyframeObservation {
  MapPointId point = 0;
  Measurement measurement;
  bool valid = true;  // false once rejected by bundle adjustment
};

struct Keyframe {
  int frame_index = 0;
  double time = 0.0;
  PoseBlock pose;
  std::vector<KeyframeObservation> observations;
  int num_valid_observations = 0;
};

struct PointData {
  std::uint64_t match_id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d reported_position = Eigen::Vector3d::Zero();  // last sent to the consumer
  std::vector<std::pair<int, int>> observers;  // (keyframe, observation index), kf ascending
  int times_matched = 0;                       // frames in which a feature was associated with it
  int times_inlier = 0;                        // ... and passed the χ² gate
};

struct FrameRecord {
  int frame_index = 0;
  double time = 0.0;
  int reference_keyframe = 0;
  Eigen::Isometry3d reference_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d online_pose = Eigen::Isometry3d::Identity();
};

struct Candidate {
  int feature = 0;
  MapPointId point = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Measurement measurement;
  bool inlier = true;
};

struct TrackingOutcome {
  PoseBlock pose;
  int num_inliers = 0;
  std::vector<char> inlier;
};

// Observations a map point needs to take part in local BA (see LocalBundleAdjustment).
constexpr std::size_t kMinBaObservations = 2;

ceres::Solver::Options TrackingSolverOptions(int iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = iterations;
  options.num_threads = 1;  // determinism
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

}  // namespace

struct RgbdSlam::Impl {
  Impl(const SlamOptions& o, const CameraIntrinsics& k)
      : options(o),
        intrinsics(k),
        huber_2dof(std::sqrt(o.chi2_threshold_2dof)),
        huber_3dof(std::sqrt(o.chi2_threshold_3dof)) {
    std::string error;
    if (!options.IsValid(&error)) {
      options_status = Status::InvalidArgument(error);
    } else if (!(k.fx > 0.0 && k.fy > 0.0 && std::isfinite(k.fx) && std::isfinite(k.fy) &&
                 std::isfinite(k.cx) && std::isfinite(k.cy) && k.width > 0 && k.height > 0 &&
                 k.min_range > 0.0 && k.max_range > k.min_range && std::isfinite(k.max_range))) {
      options_status = Status::InvalidArgument(
          "CameraIntrinsics: need fx, fy > 0, finite cx, cy, width, height > 0 and "
          "0 < min_range < max_range < inf");
    }
    model.fx = k.fx;
    model.fy = k.fy;
    model.cx = k.cx;
    model.cy = k.cy;
    model.inv_pixel_sigma = 1.0 / o.pixel_sigma;
  }

  Measurement MakeMeasurement(const Feature& f) const {
    Measurement z;
    z.pixel = f.pixel;
    if (f.depth > 0.0) {
      z.depth = f.depth;
      z.inv_depth_sigma = 1.0 / (options.depth_sigma_coefficient * f.depth * f.depth);
    }
    return z;
  }
  double Gate(const Measurement& z) const {
    return z.has_depth() ? options.chi2_threshold_3dof : options.chi2_threshold_2dof;
  }
  bool DepthUsableForPoint(double depth) const {
    return depth >= intrinsics.min_range && depth <= intrinsics.max_range;
  }

  Status ValidateFrame(const Frame& frame) const {
    if (!std::isfinite(frame.time)) {
      return Status::InvalidArgument("frame " + std::to_string(frame.index) +
                                     ": time is not finite");
    }
    if (last_time.has_value() && !(frame.time > *last_time)) {
      std::ostringstream os;
      os << "frame " << frame.index << ": time " << frame.time << " does not increase (previous "
         << *last_time << ")";
      return Status::InvalidArgument(os.str());
    }
    if (!std::isfinite(frame.gimbal_yaw) || !std::isfinite(frame.gimbal_pitch)) {
      return Status::InvalidArgument("frame " + std::to_string(frame.index) +
                                     ": gimbal angles are not finite");
    }
    for (std::size_t i = 0; i < frame.features.size(); ++i) {
      const Feature& f = frame.features[i];
      if (!f.pixel.allFinite() || !std::isfinite(f.depth)) {
        return Status::InvalidArgument("frame " + std::to_string(frame.index) + ": feature " +
                                       std::to_string(i) + " has a non-finite pixel or depth");
      }
    }
    return Status::Ok();
  }

  // --- Map bookkeeping -------------------------------------------------------------------

  MapPointId InsertPoint(std::uint64_t match_id, const Eigen::Vector3d& position) {
    const MapPointId id = next_point_id++;
    PointData& p = points[id];
    p.match_id = match_id;
    p.position = position;
    p.reported_position = position;
    match_index[match_id] = id;
    updates.push_back({id, MapPointUpdate::Kind::kInserted, position});
    return id;
  }

  void RemovePoint(MapPointId id) {
    auto it = points.find(id);
    if (it == points.end()) return;
    for (const auto& [kf, obs] : it->second.observers) {
      KeyframeObservation& o = keyframes[kf].observations[obs];
      if (o.valid) {
        o.valid = false;
        --keyframes[kf].num_valid_observations;
      }
    }
    match_index.erase(it->second.match_id);
    updates.push_back({id, MapPointUpdate::Kind::kRemoved, it->second.position});
    points.erase(it);
  }

  void RejectObservation(int kf, int obs) {
    KeyframeObservation& o = keyframes[kf].observations[obs];
    if (!o.valid) return;
    o.valid = false;
    --keyframes[kf].num_valid_observations;
    auto& observers = points.at(o.point).observers;
    observers.erase(std::find(observers.begin(), observers.end(), std::make_pair(kf, obs)));
  }

  // Records the frame's inlier matches as keyframe observations and creates map points for
  // its unassociated features with a usable depth. Returns the number of new points.
  int AddKeyframe(const Frame& frame, const PoseBlock& pose,
                  const std::vector<Candidate>& candidates, const std::vector<char>& inlier) {
    const int kf_index = static_cast<int>(keyframes.size());
    Keyframe kf;
    kf.frame_index = frame.index;
    kf.time = frame.time;
    kf.pose = pose;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!inlier[i]) continue;
      points.at(candidates[i].point)
          .observers.emplace_back(kf_index, static_cast<int>(kf.observations.size()));
      kf.observations.push_back({candidates[i].point, candidates[i].measurement, true});
    }
    const Eigen::Isometry3d world_from_camera = pose.WorldFromCamera();
    std::unordered_set<std::uint64_t> used_match_ids;  // lookup only
    int created = 0;
    for (const Feature& f : frame.features) {
      if (!DepthUsableForPoint(f.depth) || match_index.count(f.match_id) != 0 ||
          !used_match_ids.insert(f.match_id).second) {
        continue;
      }
      const Eigen::Vector3d p_w = world_from_camera * intrinsics.Unproject(f.pixel, f.depth);
      const MapPointId id = InsertPoint(f.match_id, p_w);
      points.at(id).observers.emplace_back(kf_index, static_cast<int>(kf.observations.size()));
      kf.observations.push_back({id, MakeMeasurement(f), true});
      ++created;
    }
    kf.num_valid_observations = static_cast<int>(kf.observations.size());
    keyframes.push_back(std::move(kf));
    return created;
  }

  // --- Tracking ----------------------------------------------------------------------------

  // Candidate matches by match_id, gated by the predicted pose like a projection search
  // would be: the point must lie in front of the camera and project within the image grown
  // by `association_margin` of its size on each side (a wrong id usually points far away,
  // and a point behind the camera would give an unbounded Jacobian).
  std::vector<Candidate> Associate(const Frame& frame, const Eigen::Isometry3d& predicted) {
    const Eigen::Isometry3d camera_from_world = predicted.inverse();
    const double margin_u = options.association_margin * intrinsics.width;
    const double margin_v = options.association_margin * intrinsics.height;
    std::vector<Candidate> candidates;
    std::unordered_set<MapPointId> used;  // one feature per map point (first wins)
    for (std::size_t i = 0; i < frame.features.size(); ++i) {
      const Feature& f = frame.features[i];
      const auto it = match_index.find(f.match_id);
      if (it == match_index.end() || used.count(it->second) != 0) continue;
      const PointData& point = points.at(it->second);
      const Eigen::Vector3d p_c = camera_from_world * point.position;
      if (p_c.z() < intrinsics.min_range) continue;
      const Eigen::Vector2d uv = intrinsics.Project(p_c);
      if (uv.x() < -margin_u || uv.x() > intrinsics.width + margin_u || uv.y() < -margin_v ||
          uv.y() > intrinsics.height + margin_v) {
        continue;
      }
      used.insert(it->second);
      Candidate c;
      c.feature = static_cast<int>(i);
      c.point = it->second;
      c.p_w = point.position;
      c.measurement = MakeMeasurement(f);
      // The map point is held fixed while tracking, but it carries the noise of the
      // measurements it was estimated from; with n keyframe observations of similar
      // geometry its error is ≈ N(0, Σ/n) in measurement space, so the residual covariance
      // is Σ(1 + 1/n). Whitening by Σ alone would reject ~25 % of good matches at n = 1.
      const double n = static_cast<double>(std::max<std::size_t>(1, point.observers.size()));
      c.measurement.weight = 1.0 / std::sqrt(1.0 + 1.0 / n);
      candidates.push_back(c);
    }
    return candidates;
  }

  // ORB-SLAM2-style pose optimisation: rounds of robust LM over the current inliers, each
  // followed by a χ² test of every match at the new pose. One Problem serves all rounds:
  // residual blocks are removed / re-added as matches leave / re-enter the inlier set.
  TrackingOutcome TrackPose(const std::vector<Candidate>& candidates, const PoseBlock& start) {
    TrackingOutcome out;
    out.pose = start;
    out.inlier.assign(candidates.size(), 1);
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    costs.reserve(candidates.size());
    for (const Candidate& c : candidates) {
      if (c.measurement.has_depth()) {
        costs.push_back(std::make_unique<TrackingCost<3>>(model, c.measurement, c.p_w));
      } else {
        costs.push_back(std::make_unique<TrackingCost<2>>(model, c.measurement, c.p_w));
      }
    }
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.enable_fast_removal = true;
    ceres::Problem problem(problem_options);
    PoseBlock trial = out.pose;
    problem.AddParameterBlock(trial.q, 4, &quaternion_manifold);
    problem.AddParameterBlock(trial.t, 3);
    std::vector<ceres::ResidualBlockId> blocks(candidates.size(), nullptr);
    const ceres::Solver::Options solver_options =
        TrackingSolverOptions(options.tracking_iterations);
    for (int round = 0; round < options.tracking_rounds; ++round) {
      int used = 0;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (out.inlier[i] && blocks[i] == nullptr) {
          ceres::LossFunction* loss =
              candidates[i].measurement.has_depth() ? &huber_3dof : &huber_2dof;
          blocks[i] = problem.AddResidualBlock(costs[i].get(), loss, trial.q, trial.t);
        } else if (!out.inlier[i] && blocks[i] != nullptr) {
          problem.RemoveResidualBlock(blocks[i]);
          blocks[i] = nullptr;
        }
        used += blocks[i] != nullptr;
      }
      if (used < options.min_inliers) {
        // Too few matches to trust a pose: in round 0 nothing was verified.
        if (round == 0) std::fill(out.inlier.begin(), out.inlier.end(), 0);
        break;
      }
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
      if (!summary.IsSolutionUsable() || !trial.AllFinite()) break;
      out.pose = trial;
      bool changed = false;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        const char inlier = SquaredWhitenedError(model, c.measurement, out.pose.q, out.pose.t,
                                                 c.p_w) < Gate(c.measurement);
        changed = changed || inlier != out.inlier[i];
        out.inlier[i] = inlier;
      }
      if (!changed) break;  // the next round would solve the same problem again
    }
    out.num_inliers = static_cast<int>(std::count(out.inlier.begin(), out.inlier.end(), 1));
    return out;
  }

  Eigen::Isometry3d PredictPose(const Frame& frame) const {
    const FrameRecord& last = records.back();
    if (records.size() < 2) return last.online_pose;
    const FrameRecord& before = records[records.size() - 2];
    if (!options.base_from_camera) {
      const Eigen::Isometry3d velocity = before.online_pose.inverse() * last.online_pose;
      return last.online_pose * velocity;
    }
    const Eigen::Isometry3d base_last =
        last.online_pose * options.base_from_camera(last_gimbal[0], last_gimbal[1]).inverse();
    const Eigen::Isometry3d base_before =
        before.online_pose * options.base_from_camera(before_gimbal[0], before_gimbal[1]).inverse();
    const Eigen::Isometry3d base_velocity = base_before.inverse() * base_last;
    return base_last * base_velocity *
           options.base_from_camera(frame.gimbal_yaw, frame.gimbal_pitch);
  }

  // --- Keyframe selection ------------------------------------------------------------------

  bool NeedKeyframe(const Eigen::Isometry3d& pose, const std::vector<Candidate>& candidates,
                    const std::vector<char>& inlier, int num_inliers) const {
    const int last_kf = static_cast<int>(keyframes.size()) - 1;
    const Keyframe& kf = keyframes[last_kf];
    if (num_inliers < options.keyframe_min_inliers) return true;
    const int frames_since = static_cast<int>(records.size()) - last_keyframe_record;
    if (frames_since < options.keyframe_min_interval) return false;
    int tracked_of_last_kf = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!inlier[i]) continue;
      const auto& observers = points.at(candidates[i].point).observers;
      if (!observers.empty() && observers.back().first == last_kf) ++tracked_of_last_kf;
    }
    if (tracked_of_last_kf < options.keyframe_tracked_ratio * kf.num_valid_observations) {
      return true;
    }
    const Eigen::Isometry3d kf_pose = kf.pose.WorldFromCamera();
    if ((kf_pose.translation() - pose.translation()).norm() > options.keyframe_max_translation)
      return true;
    if (RotationAngle(kf_pose, pose) > options.keyframe_max_rotation) return true;
    return frames_since >= options.keyframe_max_interval;
  }

  // --- Local bundle adjustment ----------------------------------------------------------------

  struct BaResidual {
    int keyframe;
    int observation;
    int slot;
  };

  // Returns the number of reported moves.
  int LocalBundleAdjustment() {
    const int num_kf = static_cast<int>(keyframes.size());
    const int window_begin = std::max(0, num_kf - options.ba_window_size);

    std::vector<MapPointId> local_points;
    for (int k = window_begin; k < num_kf; ++k) {
      for (const KeyframeObservation& o : keyframes[k].observations) {
        if (o.valid) local_points.push_back(o.point);
      }
    }
    std::sort(local_points.begin(), local_points.end());
    local_points.erase(std::unique(local_points.begin(), local_points.end()), local_points.end());
    // A point with a single observation is fitted exactly by its own residual and
    // carries no information about any pose: leaving it out changes nothing but the cost.
    std::erase_if(local_points, [&](MapPointId id) {
      return points.at(id).observers.size() < kMinBaObservations;
    });
    std::unordered_map<MapPointId, int> slot_of;  // lookup only
    std::vector<Eigen::Vector3d> positions(local_points.size());
    std::vector<int> fixed_candidates;
    for (std::size_t s = 0; s < local_points.size(); ++s) {
      slot_of[local_points[s]] = static_cast<int>(s);
      const PointData& p = points.at(local_points[s]);
      positions[s] = p.position;
      for (const auto& [kf, obs] : p.observers) {
        if (kf < window_begin) fixed_candidates.push_back(kf);
      }
    }
    std::sort(fixed_candidates.begin(), fixed_candidates.end(), std::greater<>());
    fixed_candidates.erase(std::unique(fixed_candidates.begin(), fixed_candidates.end()),
                           fixed_candidates.end());
    if (static_cast<int>(fixed_candidates.size()) > options.ba_max_fixed_keyframes) {
      fixed_candidates.resize(options.ba_max_fixed_keyframes);
    }
    // Keyframes in the problem: fixed ones (older) then the window; the gauge is fixed by
    // the older keyframes, or by the oldest window keyframe when there is none.
    std::vector<int> problem_keyframes(fixed_candidates.rbegin(), fixed_candidates.rend());
    const int num_fixed_outside = static_cast<int>(problem_keyframes.size());
    for (int k = window_begin; k < num_kf; ++k) problem_keyframes.push_back(k);
    const int num_fixed = num_fixed_outside > 0 ? num_fixed_outside : 1;

    std::vector<PoseBlock> poses;
    poses.reserve(problem_keyframes.size());
    for (int k : problem_keyframes) poses.push_back(keyframes[k].pose);

    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t s = 0; s < positions.size(); ++s) {
      problem.AddParameterBlock(positions[s].data(), 3);
      ordering->AddElementToGroup(positions[s].data(), 0);  // eliminated first (Schur)
    }
    for (std::size_t j = 0; j < poses.size(); ++j) {
      problem.AddParameterBlock(poses[j].q, 4, &quaternion_manifold);
      problem.AddParameterBlock(poses[j].t, 3);
      ordering->AddElementToGroup(poses[j].q, 1);
      ordering->AddElementToGroup(poses[j].t, 1);
      if (static_cast<int>(j) < num_fixed) {
        problem.SetParameterBlockConstant(poses[j].q);
        problem.SetParameterBlockConstant(poses[j].t);
      }
    }
    std::vector<BaResidual> residuals;
    for (std::size_t j = 0; j < problem_keyframes.size(); ++j) {
      const int k = problem_keyframes[j];
      const auto& observations = keyframes[k].observations;
      for (std::size_t o = 0; o < observations.size(); ++o) {
        if (!observations[o].valid) continue;
        const auto it = slot_of.find(observations[o].point);
        if (it == slot_of.end()) continue;
        const Measurement& z = observations[o].measurement;
        double* point = positions[it->second].data();
        if (z.has_depth()) {
          problem.AddResidualBlock(new BundleCost<3>(model, z), &huber_3dof, poses[j].q, poses[j].t,
                                   point);
        } else {
          problem.AddResidualBlock(new BundleCost<2>(model, z), &huber_2dof, poses[j].q, poses[j].t,
                                   point);
        }
        residuals.push_back({k, static_cast<int>(o), it->second});
      }
    }

    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::SPARSE_SCHUR;
    solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    solver_options.linear_solver_ordering = ordering;
    solver_options.max_num_iterations = options.ba_max_iterations;
    solver_options.num_threads = 1;  // determinism
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    bool usable = summary.IsSolutionUsable();
    for (const PoseBlock& p : poses) usable = usable && p.AllFinite();
    for (const Eigen::Vector3d& p : positions) usable = usable && p.allFinite();
    if (!usable) return 0;  // keep the pre-BA estimate; the next keyframe retries

    for (std::size_t j = static_cast<std::size_t>(num_fixed); j < poses.size(); ++j) {
      keyframes[problem_keyframes[j]].pose = poses[j];
    }
    int moved = 0;
    for (std::size_t s = 0; s < local_points.size(); ++s) {
      PointData& p = points.at(local_points[s]);
      p.position = positions[s];
      if ((p.position - p.reported_position).norm() > options.map_update_min_move) {
        p.reported_position = p.position;
        updates.push_back({local_points[s], MapPointUpdate::Kind::kMoved, p.position});
        ++moved;
      }
    }
    for (const BaResidual& r : residuals) {
      const Keyframe& kf = keyframes[r.keyframe];
      const Measurement& z = kf.observations[r.observation].measurement;
      if (SquaredWhitenedError(model, z, kf.pose.q, kf.pose.t, positions[r.slot]) > Gate(z)) {
        RejectObservation(r.keyframe, r.observation);
      }
    }
    culling_candidates.insert(culling_candidates.end(), local_points.begin(), local_points.end());
    return moved;
  }

  int CullPoints() {
    std::sort(culling_candidates.begin(), culling_candidates.end());
    culling_candidates.erase(std::unique(culling_candidates.begin(), culling_candidates.end()),
                             culling_candidates.end());
    int removed = 0;
    for (MapPointId id : culling_candidates) {
      const auto it = points.find(id);
      if (it == points.end()) continue;
      const PointData& p = it->second;
      const bool unobserved = p.observers.empty();
      const bool unreliable = p.times_matched >= options.cull_min_matches &&
                              p.times_inlier < options.cull_min_inlier_ratio * p.times_matched;
      if (unobserved || unreliable) {
        RemovePoint(id);
        ++removed;
      }
    }
    culling_candidates.clear();
    return removed;
  }

  // --- Per-frame driver ----------------------------------------------------------------------

  void RecordFrame(const Frame& frame, const Eigen::Isometry3d& pose) {
    FrameRecord r;
    r.frame_index = frame.index;
    r.time = frame.time;
    r.reference_keyframe = static_cast<int>(keyframes.size()) - 1;
    r.reference_from_camera = keyframes.back().pose.WorldFromCamera().inverse() * pose;
    r.online_pose = pose;
    records.push_back(r);
    before_gimbal = last_gimbal;
    last_gimbal = {frame.gimbal_yaw, frame.gimbal_pitch};
  }

  TrackResult Initialise(const Frame& frame, TrackResult result) {
    std::unordered_set<std::uint64_t> usable;
    for (const Feature& f : frame.features) {
      if (DepthUsableForPoint(f.depth)) usable.insert(f.match_id);
    }
    result.pose = options.initial_pose;
    result.predicted_pose = options.initial_pose;
    if (static_cast<int>(usable.size()) < options.min_inliers) {
      result.status = TrackStatus::kInitialising;
      return result;
    }
    const PoseBlock pose = PoseBlock::FromWorldFromCamera(options.initial_pose);
    result.num_new_points = AddKeyframe(frame, pose, {}, {});
    result.is_keyframe = true;
    result.status = TrackStatus::kOk;
    result.num_inliers = result.num_new_points;
    last_keyframe_record = 0;
    RecordFrame(frame, options.initial_pose);
    return result;
  }

  TrackResult Track(const Frame& frame, TrackResult result) {
    result.predicted_pose = PredictPose(frame);
    std::vector<Candidate> candidates = Associate(frame, result.predicted_pose);
    TrackingOutcome outcome =
        TrackPose(candidates, PoseBlock::FromWorldFromCamera(result.predicted_pose));
    if (outcome.num_inliers < options.min_inliers && records.size() >= 2) {
      // The motion prior may be wrong (a jerk); retry from the last pose (zero motion).
      const Eigen::Isometry3d& last = records.back().online_pose;
      std::vector<Candidate> retry_candidates = Associate(frame, last);
      TrackingOutcome retry = TrackPose(retry_candidates, PoseBlock::FromWorldFromCamera(last));
      if (retry.num_inliers > outcome.num_inliers) {
        outcome = std::move(retry);
        candidates = std::move(retry_candidates);
      }
    }
    result.num_matches = static_cast<int>(candidates.size());
    result.num_inliers = outcome.num_inliers;
    result.pose = outcome.pose.WorldFromCamera();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      PointData& p = points.at(candidates[i].point);
      ++p.times_matched;
      if (outcome.inlier[i]) {
        ++p.times_inlier;
      } else {
        culling_candidates.push_back(candidates[i].point);
      }
    }
    if (outcome.num_inliers < options.min_inliers) {
      result.status = TrackStatus::kLost;
      LostEvent lost;
      lost.frame_index = frame.index;
      lost.time = frame.time;
      lost.num_inliers = outcome.num_inliers;
      lost.last_pose = records.back().online_pose;
      lost_event = lost;
      return result;
    }
    result.status = TrackStatus::kOk;
    if (NeedKeyframe(result.pose, candidates, outcome.inlier, outcome.num_inliers)) {
      result.is_keyframe = true;
      result.num_new_points = AddKeyframe(frame, outcome.pose, candidates, outcome.inlier);
      result.num_moved_points = LocalBundleAdjustment();
      result.num_removed_points = CullPoints();
      result.pose = keyframes.back().pose.WorldFromCamera();  // refined by BA
      last_keyframe_record = static_cast<int>(records.size());
    }
    RecordFrame(frame, result.pose);
    return result;
  }

  SlamOptions options;
  CameraIntrinsics intrinsics;
  Status options_status;
  PinholeModel model;
  ceres::HuberLoss huber_2dof;
  ceres::HuberLoss huber_3dof;
  ceres::EigenQuaternionManifold quaternion_manifold;

  std::map<MapPointId, PointData> points;                     // ordered: deterministic iteration
  std::unordered_map<std::uint64_t, MapPointId> match_index;  // lookup only
  MapPointId next_point_id = 0;
  std::vector<Keyframe> keyframes;
  std::vector<FrameRecord> records;
  std::vector<MapPointUpdate> updates;
  std::vector<MapPointId> culling_candidates;
  std::optional<double> last_time;
  std::array<double, 2> last_gimbal = {0.0, 0.0};
  std::array<double, 2> before_gimbal = {0.0, 0.0};
  int last_keyframe_record = 0;  // records.size() when the last keyframe was made
  std::optional<LostEvent> lost_event;
};

RgbdSlam::RgbdSlam(const SlamOptions& options, const CameraIntrinsics& intrinsics)
    : impl_(std::make_unique<Impl>(options, intrinsics)) {}
RgbdSlam::~RgbdSlam() = default;
RgbdSlam::RgbdSlam(RgbdSlam&&) noexcept = default;
RgbdSlam& RgbdSlam::operator=(RgbdSlam&&) noexcept = default;

StatusOr<TrackResult> RgbdSlam::ProcessFrame(const Frame& frame) {
  Impl& s = *impl_;
  if (!s.options_status.ok()) return s.options_status;
  VANTAGE_RETURN_IF_ERROR(s.ValidateFrame(frame));
  s.last_time = frame.time;
  TrackResult result;
  result.frame_index = frame.index;
  result.time = frame.time;
  result.num_features = static_cast<int>(frame.features.size());
  if (s.lost_event.has_value()) {
    result.status = TrackStatus::kLost;
    result.pose = s.lost_event->last_pose;
    return result;
  }
  if (s.keyframes.empty()) return s.Initialise(frame, result);
  return s.Track(frame, result);
}

std::vector<MapPointUpdate> RgbdSlam::TakeMapUpdates() {
  std::vector<MapPointUpdate> out;
  out.swap(impl_->updates);
  return out;
}

std::vector<MapPoint> RgbdSlam::map_points() const {
  std::vector<MapPoint> out;
  out.reserve(impl_->points.size());
  for (const auto& [id, p] : impl_->points) {
    out.push_back({id, p.match_id, p.position, static_cast<int>(p.observers.size())});
  }
  return out;
}

std::vector<StampedPose> RgbdSlam::Trajectory() const {
  std::vector<StampedPose> out;
  out.reserve(impl_->records.size());
  for (const FrameRecord& r : impl_->records) {
    const Eigen::Isometry3d reference =
        impl_->keyframes[r.reference_keyframe].pose.WorldFromCamera();
    out.push_back({r.frame_index, r.time, reference * r.reference_from_camera});
  }
  return out;
}

std::vector<StampedPose> RgbdSlam::OnlineTrajectory() const {
  std::vector<StampedPose> out;
  out.reserve(impl_->records.size());
  for (const FrameRecord& r : impl_->records) out.push_back({r.frame_index, r.time, r.online_pose});
  return out;
}

std::vector<StampedPose> RgbdSlam::KeyframePoses() const {
  std::vector<StampedPose> out;
  out.reserve(impl_->keyframes.size());
  for (const Keyframe& k : impl_->keyframes) {
    out.push_back({k.frame_index, k.time, k.pose.WorldFromCamera()});
  }
  return out;
}

TrackStatus RgbdSlam::state() const {
  if (impl_->lost_event.has_value()) return TrackStatus::kLost;
  return impl_->keyframes.empty() ? TrackStatus::kInitialising : TrackStatus::kOk;
}

const std::optional<LostEvent>& RgbdSlam::lost_event() const {
  return impl_->lost_event;
}

}  // namespace vantage

#include "local_mapping.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <set>

namespace vantage::slam_internal {
namespace {

// Tracking::NeedNewKeyFrame constants not exposed as options.
constexpr double kLowTrackedRatio = 0.25;  // c1c: mnMatchesInliers < nRefMatches·0.25
constexpr int kMinKeyframeInliers = 15;    // c2: mnMatchesInliers > 15
constexpr double kFirstThRefRatio = 0.4;   // thRefRatio while nKFs < 2

KeyframeData KeyframeFromFrame(const TrackedFrame& cur) {
  KeyframeData kf;
  kf.frame_index = cur.index;
  kf.time = cur.time;
  kf.pose = cur.pose;
  kf.keypoints = cur.keypoints;
  kf.points.assign(cur.keypoints.size(), kNoPoint);
  return kf;
}

Eigen::Vector3d Unproject(const SlamContext& ctx, const PoseBlock& pose, const Keypoint& k) {
  return pose.WorldFromCamera() * ctx.intrinsics.Unproject(k.pixel, k.depth);  // UnprojectStereo
}

}  // namespace

bool NeedNewKeyFrame(const SlamContext& ctx, const SlamMap& map, const TrackedFrame& cur,
                     int inliers, int frames_since) {
  const SlamOptions& o = ctx.options;
  const int num_keyframes = static_cast<int>(map.keyframes().size());
  const int min_obs = num_keyframes <= 2 ? 2 : 3;  // nMinObs
  const int ref_matches = map.TrackedMapPoints(cur.reference_keyframe, min_obs);
  // Synchronous local mapping: "idle" once keyframe_min_interval frames have passed.
  const bool mapper_idle = frames_since >= o.keyframe_min_interval;
  int tracked_close = 0;
  int untracked_close = 0;
  for (std::size_t i = 0; i < cur.keypoints.size(); ++i) {
    const double d = cur.keypoints[i].depth;
    if (!(d > 0.0 && d < ctx.close_depth)) continue;
    if (cur.points[i] != kNoPoint && !cur.outlier[i]) {
      ++tracked_close;
    } else {
      ++untracked_close;
    }
  }
  const bool need_close =
      tracked_close < o.keyframe_close_tracked && untracked_close > o.keyframe_close_untracked;
  const double th_ref_ratio = num_keyframes < 2 ? kFirstThRefRatio : o.keyframe_tracked_ratio;
  const bool c1a = frames_since >= o.keyframe_max_interval;
  const bool c1b = mapper_idle;  // mMinFrames = 0
  const bool c1c = inliers < ref_matches * kLowTrackedRatio || need_close;
  const bool c2 = (inliers < ref_matches * th_ref_ratio || need_close) && inliers > kMinKeyframeInliers;
  // A busy RGB-D mapper still accepts the keyframe (queue < 3 is always true here).
  return (c1a || c1b || c1c) && c2;
}

int InitialKeyFrame(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur) {
  const int id = map->AddKeyframe(KeyframeFromFrame(*cur));
  int created = 0;
  for (std::size_t i = 0; i < cur->keypoints.size(); ++i) {
    const Keypoint& k = cur->keypoints[i];
    if (!k.has_depth()) continue;
    cur->points[i] = map->AddPoint(Unproject(ctx, cur->pose, k), id, static_cast<int>(i));
    ++created;
  }
  cur->reference_keyframe = id;
  return created;
}

NewKeyframe CreateNewKeyFrame(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur,
                              std::vector<MapPointId>* recent) {
  NewKeyframe out;
  out.id = map->AddKeyframe(KeyframeFromFrame(*cur));
  // ProcessNewKeyFrame: the tracked matches (Huber outliers too; BA decides) are observed.
  for (std::size_t i = 0; i < cur->keypoints.size(); ++i) {
    const MapPointId id = cur->points[i];
    if (id == kNoPoint) continue;
    if (map->points().count(id) == 0) {
      cur->points[i] = kNoPoint;
      continue;
    }
    map->AddObservation(id, out.id, static_cast<int>(i));
    map->UpdateNormalAndDepth(id);
    map->ComputeDistinctiveDescriptor(id);
  }
  // CreateNewKeyFrame: features with depth by increasing depth; all closer than ThDepth,
  // beyond that only until 100 points (tracked or new) are counted.
  std::vector<std::pair<double, int>> by_depth;
  for (std::size_t i = 0; i < cur->keypoints.size(); ++i) {
    if (cur->keypoints[i].has_depth()) by_depth.emplace_back(cur->keypoints[i].depth, i);
  }
  std::sort(by_depth.begin(), by_depth.end());
  int counted = 0;
  for (const auto& [depth, i] : by_depth) {
    if (cur->points[i] == kNoPoint) {
      cur->points[i] = map->AddPoint(Unproject(ctx, cur->pose, cur->keypoints[i]), out.id, i);
      cur->outlier[i] = 0;
      recent->push_back(cur->points[i]);
      ++out.new_points;
    }
    ++counted;
    if (depth > ctx.close_depth && counted > ctx.options.keyframe_min_new_points) break;
  }
  map->UpdateConnections(out.id);
  cur->reference_keyframe = out.id;
  return out;
}

int MapPointCulling(const SlamContext& ctx, SlamMap* map, int current_keyframe,
                    std::vector<MapPointId>* recent) {
  const SlamOptions& o = ctx.options;
  int removed = 0;
  std::vector<MapPointId> keep;
  for (MapPointId id : *recent) {
    const auto it = map->points().find(id);
    if (it == map->points().end()) continue;
    const MapPointData& p = it->second;
    const int age = current_keyframe - p.first_keyframe;
    if (p.FoundRatio() < o.cull_min_found_ratio ||
        (age >= 2 && p.num_obs <= o.cull_max_observations)) {
      map->RemovePoint(id);
      ++removed;
    } else if (age < 3) {
      keep.push_back(id);  // still on probation
    }
  }
  *recent = std::move(keep);
  return removed;
}

}  // namespace vantage::slam_internal

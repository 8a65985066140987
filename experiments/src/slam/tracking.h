#pragma once
// Internal: ORB-SLAM2's tracking steps on a TrackedFrame (Tracking.cc, ORBmatcher.cc,
// Optimizer::PoseOptimization). All functions are deterministic.

#include <cstdint>
#include <vector>

#include "slam_map.h"

namespace vantage::slam_internal {

// The local map of one frame (Tracking::mvpLocalKeyFrames, mvpLocalMapPoints).
struct LocalMap {
  std::vector<int> keyframes;
  std::vector<MapPointId> points;
  int reference_keyframe = -1;  // the keyframe sharing most points (mpReferenceKF)
};

// ORBmatcher::SearchByProjection(Frame&, const Frame&, th, bMono=false): the last frame's
// inlier map points projected at cur.pose, matched within th·scale^octave px. Returns the
// number of new matches written into cur.points.
int SearchByProjectionFromLastFrame(const SlamContext& ctx, const SlamMap& map,
                                    const TrackedFrame& last, TrackedFrame* cur, double th);

// Optimizer::PoseOptimization: rounds of Levenberg–Marquardt from the initial cur.pose over
// the inliers, each followed by a χ² test of every match. Sets cur.outlier and cur.pose;
// returns the number of inliers. Non-finite solutions keep the initial pose.
int PoseOptimization(const SlamContext& ctx, const SlamMap& map, TrackedFrame* cur);

// Tracking::UpdateLocalMap (UpdateLocalKeyFrames + UpdateLocalPoints). `stamp` is a
// per-frame counter used to mark points and keyframes already taken.
void UpdateLocalMap(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur, std::int64_t stamp,
                    LocalMap* local);

// Tracking::SearchLocalPoints with ORBmatcher::SearchByProjection(Frame&, vector<MapPoint*>&,
// th): local points not yet matched, in the frustum (MapPoint/Frame::isInFrustum), matched
// by descriptor with the nearest-neighbour ratio test. Returns the new matches.
int SearchLocalPoints(const SlamContext& ctx, SlamMap* map, const LocalMap& local,
                      TrackedFrame* cur, std::int64_t stamp);

}  // namespace vantage::slam_internal

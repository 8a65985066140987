#pragma once
// Internal: keyframe decision and ORB-SLAM2's local mapping, run synchronously (Tracking::
// NeedNewKeyFrame / CreateNewKeyFrame, LocalMapping::ProcessNewKeyFrame / MapPointCulling,
// Optimizer::LocalBundleAdjustment).

#include <vector>

#include "slam_map.h"

namespace vantage::slam_internal {

// Tracking::NeedNewKeyFrame for RGB-D. `inliers` = mnMatchesInliers, `frames_since` = frames
// since the last keyframe (mCurrentFrame.mnId − mnLastKeyFrameId).
bool NeedNewKeyFrame(const SlamContext& ctx, const SlamMap& map, const TrackedFrame& cur,
                     int inliers, int frames_since);

struct NewKeyframe {
  int id = -1;
  int new_points = 0;
};

// Tracking::CreateNewKeyFrame + LocalMapping::ProcessNewKeyFrame: a keyframe from the
// current frame (its matches, outliers included, become observations), new points from the
// closest features with depth, connections updated. New points are appended to *recent.
NewKeyframe CreateNewKeyFrame(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur,
                              std::vector<MapPointId>* recent);

// Creates the first keyframe with a point for every feature with depth
// (Tracking::StereoInitialization). Returns the number of points.
int InitialKeyFrame(const SlamContext& ctx, SlamMap* map, TrackedFrame* cur);

// LocalMapping::MapPointCulling over the recently added points. Returns removed points.
int MapPointCulling(const SlamContext& ctx, SlamMap* map, int current_keyframe,
                    std::vector<MapPointId>* recent);

// LocalMapping::CreateNewMapPoints for the keypoints with depth of the new keyframe that
// have no point: matched (projection search at their depth, TH_LOW, epipolar check) with
// unmatched keypoints of its best covisible keyframes, triangulated or unprojected, checked
// as ORB-SLAM2 does. New points are appended to *recent. Returns the number created.
int CreateNewMapPoints(const SlamContext& ctx, SlamMap* map, int keyframe,
                       std::vector<MapPointId>* recent);

// Optimizer::LocalBundleAdjustment around `keyframe`. Returns the number of reported moves.
int LocalBundleAdjustment(const SlamContext& ctx, SlamMap* map, int keyframe);

}  // namespace vantage::slam_internal

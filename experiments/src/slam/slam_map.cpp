#include "slam_map.h"

#include <algorithm>
#include <numeric>

namespace vantage::slam_internal {

PoseBlock PoseBlock::FromCameraFromWorld(const Eigen::Isometry3d& camera_from_world) {
  Eigen::Quaterniond q(camera_from_world.rotation());
  q.normalize();
  PoseBlock block;
  Eigen::Map<Eigen::Quaterniond>(block.q) = q;
  Eigen::Map<Eigen::Vector3d>(block.t) = camera_from_world.translation();
  return block;
}

Eigen::Isometry3d PoseBlock::CameraFromWorld() const {
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  camera_from_world.linear() = Eigen::Map<const Eigen::Quaterniond>(q).normalized().matrix();
  camera_from_world.translation() = Eigen::Map<const Eigen::Vector3d>(t);
  return camera_from_world;
}

bool PoseBlock::AllFinite() const {
  return std::all_of(std::begin(q), std::end(q), [](double v) { return std::isfinite(v); }) &&
         std::all_of(std::begin(t), std::end(t), [](double v) { return std::isfinite(v); });
}

void SlamContext::Init(const SlamOptions& o, const CameraIntrinsics& k) {
  options = o;
  intrinsics = k;
  model.fx = k.fx;
  model.fy = k.fy;
  model.cx = k.cx;
  model.cy = k.cy;
  model.bf = o.virtual_baseline * k.fx;  // Camera.bf
  close_depth = o.close_depth_baselines * o.virtual_baseline;  // mThDepth = bf·ThDepth/fx
  scale.clear();
  inv_sigma.clear();
  // ORBextractor: mvScaleFactor[i] = scaleFactor^i, mvLevelSigma2[i] = mvScaleFactor[i]².
  for (int level = 0; level < std::max(1, o.pyramid.levels); ++level) {
    scale.push_back(o.pyramid.Scale(level));
    inv_sigma.push_back(1.0 / scale.back());
  }
  log_scale_factor = std::log(o.pyramid.scale_factor);
}

Measurement MakeMeasurement(const SlamContext& ctx, const Keypoint& k) {
  Measurement z;
  z.pixel = k.pixel;
  z.has_right = k.has_depth();
  z.u_right = k.u_right;
  z.inv_sigma = ctx.inv_sigma[std::clamp(k.octave, 0, ctx.levels() - 1)];
  return z;
}

void TrackedFrame::Init(const SlamContext& ctx, const Frame& frame) {
  index = frame.index;
  time = frame.time;
  keypoints.clear();
  keypoints.reserve(frame.features.size());
  std::vector<Eigen::Vector2d> pixels;
  std::vector<int> octaves;
  pixels.reserve(frame.features.size());
  octaves.reserve(frame.features.size());
  for (const Feature& f : frame.features) {
    Keypoint k;
    k.pixel = f.pixel;
    k.octave = f.octave;
    k.descriptor = f.descriptor;
    if (f.depth > 0.0) {  // Frame::ComputeStereoFromRGBD
      k.depth = f.depth;
      k.u_right = f.pixel.x() - ctx.model.bf / f.depth;
    }
    keypoints.push_back(k);
    pixels.push_back(k.pixel);
    octaves.push_back(k.octave);
  }
  grid.Build(ctx.intrinsics.width, ctx.intrinsics.height, pixels, octaves);
  points.assign(keypoints.size(), kNoPoint);
  outlier.assign(keypoints.size(), 0);
  reference_keyframe = -1;
}

int MapPointData::PredictScale(double distance, const SlamContext& ctx) const {
  // MapPoint::PredictScale: ceil(log(dmax / d) / log(scaleFactor)), clamped to the pyramid.
  const double ratio = max_distance / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / ctx.log_scale_factor));
  return std::clamp(level, 0, ctx.levels() - 1);
}

int SlamMap::AddKeyframe(KeyframeData kf) {
  keyframes_.push_back(std::move(kf));
  return static_cast<int>(keyframes_.size()) - 1;
}

MapPointId SlamMap::AddPoint(const Eigen::Vector3d& position, int keyframe, int keypoint) {
  const MapPointId id = next_id_++;
  MapPointData& p = points_[id];
  p.position = position;
  p.reported_position = position;
  p.reference_keyframe = keyframe;
  p.first_keyframe = keyframe;
  AddObservation(id, keyframe, keypoint);
  ComputeDistinctiveDescriptor(id);
  UpdateNormalAndDepth(id);
  updates_.push_back({id, MapPointUpdate::Kind::kInserted, position});
  return id;
}

void SlamMap::AddObservation(MapPointId id, int keyframe, int keypoint) {
  MapPointData& p = points_.at(id);
  if (!p.observations.emplace(keyframe, keypoint).second) return;
  KeyframeData& kf = keyframes_[keyframe];
  p.num_obs += kf.keypoints[keypoint].has_depth() ? 2 : 1;  // MapPoint::AddObservation
  kf.points[keypoint] = id;
}

void SlamMap::EraseObservation(MapPointId id, int keyframe) {
  const auto it = points_.find(id);
  if (it == points_.end()) return;
  MapPointData& p = it->second;
  const auto obs = p.observations.find(keyframe);
  if (obs == p.observations.end()) return;
  KeyframeData& kf = keyframes_[keyframe];
  p.num_obs -= kf.keypoints[obs->second].has_depth() ? 2 : 1;
  kf.points[obs->second] = kNoPoint;
  p.observations.erase(obs);
  if (p.reference_keyframe == keyframe && !p.observations.empty()) {
    p.reference_keyframe = p.observations.begin()->first;
  }
  if (p.num_obs <= 2) RemovePoint(id);  // MapPoint::EraseObservation: nObs <= 2 → bad
}

void SlamMap::RemovePoint(MapPointId id) {
  const auto it = points_.find(id);
  if (it == points_.end()) return;
  for (const auto& [kf, keypoint] : it->second.observations) {
    keyframes_[kf].points[keypoint] = kNoPoint;
  }
  updates_.push_back({id, MapPointUpdate::Kind::kRemoved, it->second.position});
  points_.erase(it);
}

void SlamMap::UpdateNormalAndDepth(MapPointId id) {
  MapPointData& p = points_.at(id);
  if (p.observations.empty()) return;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& [kf, keypoint] : p.observations) {
    const Eigen::Vector3d d = p.position - keyframes_[kf].pose.Center();
    normal += d.normalized();
  }
  p.normal = normal.normalized();
  const KeyframeData& ref = keyframes_[p.reference_keyframe];
  const double distance = (p.position - ref.pose.Center()).norm();
  const int level = std::clamp(ref.keypoints[p.observations.at(p.reference_keyframe)].octave, 0,
                               ctx_->levels() - 1);
  p.max_distance = distance * ctx_->scale[level];
  p.min_distance = p.max_distance / ctx_->scale.back();
}

void SlamMap::ComputeDistinctiveDescriptor(MapPointId id) {
  MapPointData& p = points_.at(id);
  std::vector<const Descriptor*> descriptors;
  for (const auto& [kf, keypoint] : p.observations) {
    descriptors.push_back(&keyframes_[kf].keypoints[keypoint].descriptor);
  }
  const std::size_t n = descriptors.size();
  if (n == 0) return;
  // The descriptor with the least median distance to the others.
  int best_median = std::numeric_limits<int>::max();
  std::size_t best = 0;
  std::vector<int> distances(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) distances[j] = HammingDistance(*descriptors[i], *descriptors[j]);
    std::sort(distances.begin(), distances.end());
    const int median = distances[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  p.descriptor = *descriptors[best];
}

namespace {

void OrderNeighbours(KeyframeData& kf) {
  std::vector<std::pair<int, int>> by_weight;  // (weight, id)
  for (const auto& [id, weight] : kf.connections) by_weight.emplace_back(weight, id);
  std::sort(by_weight.begin(), by_weight.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  kf.ordered_neighbours.clear();
  for (const auto& [weight, id] : by_weight) kf.ordered_neighbours.push_back(id);
}

}  // namespace

void SlamMap::UpdateConnections(int keyframe) {
  KeyframeData& kf = keyframes_[keyframe];
  std::map<int, int> counter;
  for (MapPointId id : kf.points) {
    if (id == kNoPoint) continue;
    const auto it = points_.find(id);
    if (it == points_.end()) continue;
    for (const auto& [other, keypoint] : it->second.observations) {
      if (other != keyframe) ++counter[other];
    }
  }
  if (counter.empty()) return;
  const int th = ctx_->options.covisibility_min_weight;
  int best = counter.begin()->first;
  for (const auto& [other, weight] : counter) {
    if (weight > counter[best]) best = other;
  }
  kf.connections.clear();
  for (const auto& [other, weight] : counter) {
    if (weight < th && other != best) continue;
    kf.connections[other] = weight;
    KeyframeData& neighbour = keyframes_[other];
    neighbour.connections[keyframe] = weight;  // KeyFrame::AddConnection
    OrderNeighbours(neighbour);
  }
  OrderNeighbours(kf);
  if (kf.parent < 0 && keyframe != 0 && !kf.ordered_neighbours.empty()) {
    kf.parent = kf.ordered_neighbours.front();  // the first connection fixes the parent
    keyframes_[kf.parent].children.push_back(keyframe);
  }
}

bool SlamMap::MovePoint(MapPointId id, const Eigen::Vector3d& position) {
  MapPointData& p = points_.at(id);
  p.position = position;
  if ((p.position - p.reported_position).norm() <= ctx_->options.map_update_min_move) return false;
  p.reported_position = p.position;
  updates_.push_back({id, MapPointUpdate::Kind::kMoved, p.position});
  return true;
}

int SlamMap::TrackedMapPoints(int keyframe, int min_obs) const {
  int n = 0;
  for (MapPointId id : keyframes_[keyframe].points) {
    if (id == kNoPoint) continue;
    const auto it = points_.find(id);
    if (it != points_.end() && it->second.num_obs >= min_obs) ++n;
  }
  return n;
}

}  // namespace vantage::slam_internal

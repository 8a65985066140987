#include "vantage/map/information_map.h"

#include <sstream>
#include <string>

#include "information_map_impl.h"

namespace vantage {
namespace {

std::string FormatPoint(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace

const OptionSchema<InformationMapOptions>& InformationMapOptions::Schema() {
  using O = InformationMapOptions;
  // Smallest voxel edge [m]: 5 cm voxels (8x finer than the paper's) peak at ~140 MB in
  // mapping_eval; 1 cm voxels took 10 GB within a minute (docs/configs.md, "Ranges").
  constexpr double kMinMapResolution = 0.05;
  constexpr double kMaxMapResolution = 100.0;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "map.resolution", .unit = "m", .doc = "voxel edge length (Table I)",
                .lo = kMinMapResolution, .hi = kMaxMapResolution},
               &O::resolution)
          .Include(&O::fisher, FisherOptions::Schema());
  return s;
}

StatusOr<InformationMap> InformationMap::Create(const InformationMapOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return InformationMap(std::make_unique<Impl>(options));
}

InformationMap::InformationMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
InformationMap::InformationMap(InformationMap&&) noexcept = default;
InformationMap& InformationMap::operator=(InformationMap&&) noexcept = default;
InformationMap::~InformationMap() = default;

Status InformationMap::Insert(PointId id, const Eigen::Vector3d& position) {
  const std::optional<VoxelKey> key = KeyOf(position);
  if (!key) {
    return Status::InvalidArgument("point id " + std::to_string(id) + ": position " +
                                   FormatPoint(position) +
                                   " is non-finite or outside the map's key range");
  }
  if (Count(*key) >= kMaxPointsPerVoxel) {
    return Status::FailedPrecondition("point id " + std::to_string(id) + ": voxel of " +
                                      FormatPoint(position) + " already holds the maximum " +
                                      std::to_string(kMaxPointsPerVoxel) + " points");
  }
  const std::uint64_t packed = internal::Pack(*key);
  if (!impl_->points.Insert(id, Impl::Point{position, packed}).second) {
    return Status::AlreadyExists("point id " + std::to_string(id) + " is already in the map");
  }
  impl_->ChangeCount(packed, +1);
  return Status::Ok();
}

Status InformationMap::Move(PointId id, const Eigen::Vector3d& position) {
  Impl::Point* point = impl_->points.Find(id);
  if (point == nullptr) {
    return Status::NotFound("point id " + std::to_string(id) + " is not in the map");
  }
  const std::optional<VoxelKey> key = KeyOf(position);
  if (!key) {
    return Status::InvalidArgument("point id " + std::to_string(id) + ": new position " +
                                   FormatPoint(position) +
                                   " is non-finite or outside the map's key range");
  }
  const std::uint64_t packed = internal::Pack(*key);
  if (packed != point->voxel) {
    if (Count(*key) >= kMaxPointsPerVoxel) {
      return Status::FailedPrecondition("point id " + std::to_string(id) + ": voxel of " +
                                        FormatPoint(position) + " already holds the maximum " +
                                        std::to_string(kMaxPointsPerVoxel) + " points");
    }
    const std::uint64_t old_voxel = point->voxel;
    point->voxel = packed;
    impl_->ChangeCount(old_voxel, -1);
    impl_->ChangeCount(packed, +1);
  }
  point->position = position;
  return Status::Ok();
}

Status InformationMap::Remove(PointId id) {
  const Impl::Point* point = impl_->points.Find(id);
  if (point == nullptr) {
    return Status::NotFound("point id " + std::to_string(id) + " is not in the map");
  }
  const std::uint64_t voxel = point->voxel;
  impl_->points.Erase(id);
  impl_->ChangeCount(voxel, -1);
  return Status::Ok();
}

void InformationMap::Clear() {
  impl_->brick_index.Clear();
  impl_->bricks.clear();
  impl_->free_bricks.clear();
  impl_->num_voxels = 0;
  impl_->points.Clear();
  impl_->columns.Clear();
}

void InformationMap::Reserve(std::size_t num_points, std::size_t num_voxels) {
  impl_->points.Reserve(num_points);
  // At least one brick per kBrickCells voxels; sparse maps need more and grow as usual.
  const std::size_t num_bricks = (num_voxels + Impl::kBrickCells - 1) / Impl::kBrickCells;
  impl_->brick_index.Reserve(num_bricks);
  impl_->bricks.reserve(num_bricks);
}

const InformationMapOptions& InformationMap::options() const {
  return impl_->options;
}
double InformationMap::resolution() const {
  return impl_->options.resolution;
}
std::size_t InformationMap::num_points() const {
  return impl_->points.size();
}
std::size_t InformationMap::num_voxels() const {
  return impl_->num_voxels;
}

std::optional<VoxelKey> InformationMap::KeyOf(const Eigen::Vector3d& p) const {
  return impl_->KeyOf(p);
}

Eigen::Vector3d InformationMap::CenterOf(const VoxelKey& key) const {
  return impl_->CenterOf(key);
}

std::optional<Eigen::Vector3d> InformationMap::PointPosition(PointId id) const {
  const Impl::Point* point = impl_->points.Find(id);
  if (point == nullptr) return std::nullopt;
  return point->position;
}

int InformationMap::Count(const VoxelKey& key) const {
  const Impl::Cell* c = impl_->FindCell(key);
  return c == nullptr ? 0 : c->count;
}

double InformationMap::Distribution(const VoxelKey& key) const {
  return impl_->StoredDistribution(key);
}

double InformationMap::Fisher(const Eigen::Vector3d& camera, const VoxelKey& key) const {
  return FisherInformation(impl_->options.fisher, camera, impl_->CenterOf(key));
}

double InformationMap::Weighted(const Eigen::Vector3d& camera, const VoxelKey& key) const {
  const double distribution = impl_->StoredDistribution(key);
  if (distribution == 0.0) return 0.0;  // empty voxel (I^D > 0 for every occupied one)
  return distribution * FisherInformation(impl_->options.fisher, camera, impl_->CenterOf(key));
}

double InformationMap::Weighted(const Eigen::Vector3d& camera, const VoxelView& v) const {
  return v.distribution * FisherInformation(impl_->options.fisher, camera, v.center);
}

}  // namespace vantage

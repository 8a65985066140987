#include "vantage/map/information_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "flat_hash_map.h"

namespace vantage {
namespace {

constexpr int kMaxKey = 2 * kVoxelKeyOffset - 1;  // 65535: keys are 16 bit per axis
constexpr int kKeyBits = 16;

std::uint64_t Pack(int x, int y, int z) {
  return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << kKeyBits) |
         (static_cast<std::uint64_t>(z) << (2 * kKeyBits));
}
std::uint64_t Pack(const VoxelKey& k) {
  return Pack(k.x, k.y, k.z);
}
VoxelKey Unpack(std::uint64_t packed) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kKeyBits) - 1;
  return {static_cast<std::uint16_t>(packed & kMask),
          static_cast<std::uint16_t>((packed >> kKeyBits) & kMask),
          static_cast<std::uint16_t>((packed >> (2 * kKeyBits)) & kMask)};
}
std::uint64_t PackColumn(int x, int y) {
  return Pack(x, y, 0);
}

// I^D (Eq. 6-8) from S1 = Σ N^D and S2 = Σ (N^D)² over the 27-voxel neighbourhood.
double DistributionFromSums(std::int64_t s1, std::int64_t s2) {
  const double mean = static_cast<double>(s1) / kNeighbourhoodSize;
  // N_ne² σ² = N_ne S2 − S1², exact in integers (≥ 0 by Cauchy-Schwarz).
  const std::int64_t numerator = std::max<std::int64_t>(0, kNeighbourhoodSize * s2 - s1 * s1);
  const double sigma = std::sqrt(static_cast<double>(numerator)) / kNeighbourhoodSize;
  return mean * (1.0 + std::exp(-sigma));
}

std::string FormatPoint(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace

const char* InformationLayerName(InformationLayer layer) {
  switch (layer) {
    case InformationLayer::kFisher:
      return "fisher";
    case InformationLayer::kDistribution:
      return "distribution";
    case InformationLayer::kWeighted:
      return "weighted";
  }
  return "unknown";
}

bool InformationMapOptions::IsValid(std::string* error) const {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    if (error != nullptr) {
      std::ostringstream os;
      os << "InformationMapOptions.resolution must be finite and > 0 (got " << resolution << ")";
      *error = os.str();
    }
    return false;
  }
  return fisher.IsValid(error);
}

struct InformationMap::Impl {
  struct Voxel {
    std::int32_t count = 0;   // N^D
    std::int32_t s1 = 0;      // Σ N^D over the 27-neighbourhood (this voxel included)
    std::int64_t s2 = 0;      // Σ (N^D)² over the neighbourhood
    std::uint32_t order = 0;  // index in voxel_order
  };
  struct Point {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    std::uint64_t voxel = 0;  // packed key
  };

  explicit Impl(const InformationMapOptions& o)
      : options(o), inverse_resolution(1.0 / o.resolution) {}

  std::optional<VoxelKey> KeyOf(const Eigen::Vector3d& p) const {
    std::array<std::uint16_t, 3> k{};
    for (int axis = 0; axis < 3; ++axis) {
      // Same arithmetic as octomap::OcTreeBaseImpl::coordToKey (multiply by 1/resolution).
      const double scaled = std::floor(inverse_resolution * p[axis]);
      if (!std::isfinite(scaled)) return std::nullopt;
      const double key = scaled + kVoxelKeyOffset;
      if (key < 0.0 || key > kMaxKey) return std::nullopt;
      k[axis] = static_cast<std::uint16_t>(key);
    }
    return VoxelKey{k[0], k[1], k[2]};
  }

  Eigen::Vector3d CenterOf(const VoxelKey& key) const {
    const double r = options.resolution;
    return {(static_cast<int>(key.x) - kVoxelKeyOffset + 0.5) * r,
            (static_cast<int>(key.y) - kVoxelKeyOffset + 0.5) * r,
            (static_cast<int>(key.z) - kVoxelKeyOffset + 0.5) * r};
  }

  // Calls f(packed neighbour key) for the in-range voxels of the 3×3×3 neighbourhood.
  template <typename F>
  static void ForEachNeighbour(std::uint64_t packed, F&& f) {
    const VoxelKey k = Unpack(packed);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = k.z + dz;
      if (z < 0 || z > kMaxKey) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = k.y + dy;
        if (y < 0 || y > kMaxKey) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = k.x + dx;
          if (x < 0 || x > kMaxKey) continue;
          f(Pack(x, y, z));
        }
      }
    }
  }

  bool VoxelFull(std::uint64_t packed) const {
    const Voxel* v = voxels.Find(packed);
    return v != nullptr && v->count >= kMaxPointsPerVoxel;
  }

  // N^D of voxel `packed` changes by delta (±1); updates S1/S2 of its occupied neighbours,
  // creates the voxel when it becomes occupied and removes it when it becomes empty.
  void ChangeCount(std::uint64_t packed, int delta) {
    Voxel* self = voxels.Find(packed);
    if (self == nullptr) {
      Voxel fresh;
      ForEachNeighbour(packed, [&](std::uint64_t n) {
        if (const Voxel* v = voxels.Find(n)) {
          fresh.s1 += v->count;
          fresh.s2 += static_cast<std::int64_t>(v->count) * v->count;
        }
      });
      fresh.order = static_cast<std::uint32_t>(voxel_order.size());
      self = voxels.Insert(packed, fresh).first;
      voxel_order.push_back(packed);
      AddToColumn(packed);
    }
    const std::int64_t old_count = self->count;
    const std::int64_t new_count = old_count + delta;
    const std::int64_t ds2 = new_count * new_count - old_count * old_count;
    ForEachNeighbour(packed, [&](std::uint64_t n) {
      if (Voxel* v = voxels.Find(n)) {
        v->s1 += delta;
        v->s2 += ds2;
      }
    });
    self->count = static_cast<std::int32_t>(new_count);
    if (new_count == 0) RemoveVoxel(packed, self->order);
  }

  void RemoveVoxel(std::uint64_t packed, std::uint32_t order) {
    const std::uint64_t last = voxel_order.back();
    voxel_order[order] = last;
    voxels.Find(last)->order = order;
    voxel_order.pop_back();
    RemoveFromColumn(packed);
    voxels.Erase(packed);
  }

  void AddToColumn(std::uint64_t packed) {
    const VoxelKey k = Unpack(packed);
    columns.Insert(PackColumn(k.x, k.y), {}).first->push_back(k.z);
  }
  void RemoveFromColumn(std::uint64_t packed) {
    const VoxelKey k = Unpack(packed);
    const std::uint64_t column_key = PackColumn(k.x, k.y);
    std::vector<std::uint16_t>* column = columns.Find(column_key);
    auto it = std::find(column->begin(), column->end(), k.z);
    *it = column->back();
    column->pop_back();
    if (column->empty()) columns.Erase(column_key);
  }

  VoxelView View(std::uint64_t packed, const Voxel& v) const {
    VoxelView view;
    view.key = Unpack(packed);
    view.center = CenterOf(view.key);
    view.count = v.count;
    view.distribution = DistributionFromSums(v.s1, v.s2);
    return view;
  }

  // Inclusive key range [lo, hi] of the cells overlapping [c − r, c + r] on one axis.
  std::pair<int, int> KeyRange(double c, double r) const {
    const double lo = std::floor(inverse_resolution * (c - r)) + kVoxelKeyOffset;
    const double hi = std::floor(inverse_resolution * (c + r)) + kVoxelKeyOffset;
    return {static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(kMaxKey))),
            static_cast<int>(std::clamp(hi, 0.0, static_cast<double>(kMaxKey)))};
  }

  InformationMapOptions options;
  double inverse_resolution;
  internal::FlatHashMap<Voxel> voxels;                        // packed key → voxel
  std::vector<std::uint64_t> voxel_order;                     // dense, insertion order
  internal::FlatHashMap<Point> points;                        // id → point
  internal::FlatHashMap<std::vector<std::uint16_t>> columns;  // packed (x, y) → occupied z keys
};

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
  if (impl_->points.Find(id) != nullptr) {
    return Status::AlreadyExists("point id " + std::to_string(id) + " is already in the map");
  }
  const std::optional<VoxelKey> key = KeyOf(position);
  if (!key) {
    return Status::InvalidArgument("point id " + std::to_string(id) + ": position " +
                                   FormatPoint(position) +
                                   " is non-finite or outside the map's key range");
  }
  const std::uint64_t packed = Pack(*key);
  if (impl_->VoxelFull(packed)) {
    return Status::FailedPrecondition("point id " + std::to_string(id) + ": voxel of " +
                                      FormatPoint(position) + " already holds the maximum " +
                                      std::to_string(kMaxPointsPerVoxel) + " points");
  }
  impl_->points.Insert(id, Impl::Point{position, packed});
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
  const std::uint64_t packed = Pack(*key);
  if (packed != point->voxel) {
    if (impl_->VoxelFull(packed)) {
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
  impl_->voxels.Clear();
  impl_->voxel_order.clear();
  impl_->points.Clear();
  impl_->columns.Clear();
}

void InformationMap::Reserve(std::size_t num_points, std::size_t num_voxels) {
  impl_->points.Reserve(num_points);
  impl_->voxels.Reserve(num_voxels);
  impl_->voxel_order.reserve(num_voxels);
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
  return impl_->voxel_order.size();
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
  const Impl::Voxel* v = impl_->voxels.Find(Pack(key));
  return v == nullptr ? 0 : v->count;
}

double InformationMap::Distribution(const VoxelKey& key) const {
  const Impl::Voxel* v = impl_->voxels.Find(Pack(key));
  return v == nullptr ? 0.0 : DistributionFromSums(v->s1, v->s2);
}

double InformationMap::Fisher(const Eigen::Vector3d& camera, const VoxelKey& key) const {
  return FisherInformation(impl_->options.fisher, camera, impl_->CenterOf(key));
}

double InformationMap::Weighted(const Eigen::Vector3d& camera, const VoxelKey& key) const {
  const Impl::Voxel* v = impl_->voxels.Find(Pack(key));
  if (v == nullptr) return 0.0;
  return DistributionFromSums(v->s1, v->s2) *
         FisherInformation(impl_->options.fisher, camera, impl_->CenterOf(key));
}

double InformationMap::Layer(InformationLayer layer, const Eigen::Vector3d& camera,
                             const VoxelKey& key) const {
  switch (layer) {
    case InformationLayer::kFisher:
      return Fisher(camera, key);
    case InformationLayer::kDistribution:
      return Distribution(key);
    case InformationLayer::kWeighted:
      return Weighted(camera, key);
  }
  return 0.0;  // unreachable: all enumerators handled above
}

void InformationMap::ForEachVoxelWithin(const Eigen::Vector3d& center, double radius,
                                        const std::function<void(const VoxelView&)>& f) const {
  if (!center.allFinite() || !std::isfinite(radius) || radius < 0.0) return;
  const double r2 = radius * radius;
  const auto [x0, x1] = impl_->KeyRange(center.x(), radius);
  const auto [y0, y1] = impl_->KeyRange(center.y(), radius);
  const auto [z0, z1] = impl_->KeyRange(center.z(), radius);
  const double box_cells = double(x1 - x0 + 1) * double(y1 - y0 + 1) * double(z1 - z0 + 1);
  if (box_cells > static_cast<double>(impl_->voxel_order.size())) {
    for (std::uint64_t packed : impl_->voxel_order) {
      const Impl::Voxel& v = *impl_->voxels.Find(packed);
      const VoxelView view = impl_->View(packed, v);
      if ((view.center - center).squaredNorm() <= r2) f(view);
    }
    return;
  }
  for (int z = z0; z <= z1; ++z) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::uint64_t packed = Pack(x, y, z);
        const Impl::Voxel* v = impl_->voxels.Find(packed);
        if (v == nullptr) continue;
        const Eigen::Vector3d c = impl_->CenterOf(Unpack(packed));
        if ((c - center).squaredNorm() <= r2) f(impl_->View(packed, *v));
      }
    }
  }
}

void InformationMap::ForEachVoxel(const std::function<void(const VoxelView&)>& f) const {
  for (std::uint64_t packed : impl_->voxel_order)
    f(impl_->View(packed, *impl_->voxels.Find(packed)));
}

std::optional<double> InformationMap::SurfaceHeight(double x, double y, double radius) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(radius) || radius < 0.0) {
    return std::nullopt;
  }
  const double r2 = radius * radius;
  std::optional<int> best_z;
  auto consider = [&](int kx, int ky, int kz) {
    const Eigen::Vector3d c = impl_->CenterOf(
        VoxelKey{static_cast<std::uint16_t>(kx), static_cast<std::uint16_t>(ky), 0});
    const double dx = c.x() - x, dy = c.y() - y;
    if (dx * dx + dy * dy <= r2 && (!best_z || kz > *best_z)) best_z = kz;
  };
  const auto [x0, x1] = impl_->KeyRange(x, radius);
  const auto [y0, y1] = impl_->KeyRange(y, radius);
  const double box_columns = double(x1 - x0 + 1) * double(y1 - y0 + 1);
  if (box_columns > static_cast<double>(impl_->voxel_order.size())) {
    for (std::uint64_t packed : impl_->voxel_order) {
      const VoxelKey k = Unpack(packed);
      consider(k.x, k.y, k.z);
    }
  } else {
    for (int ky = y0; ky <= y1; ++ky) {
      for (int kx = x0; kx <= x1; ++kx) {
        const std::vector<std::uint16_t>* column = impl_->columns.Find(PackColumn(kx, ky));
        if (column == nullptr) continue;
        consider(kx, ky, *std::max_element(column->begin(), column->end()));
      }
    }
  }
  if (!best_z) return std::nullopt;
  return (*best_z - kVoxelKeyOffset + 0.5) * impl_->options.resolution;
}

}  // namespace vantage

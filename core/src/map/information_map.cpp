#include "vantage/map/information_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "flat_hash_map.h"
#include "huge_page_allocator.h"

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

// Storage: voxels live in bricks of 8×8×2 cells (a flat hash map from the brick key to an
// index into a brick array), so the 27-voxel neighbourhood of a count change touches at most 8
// bricks (on average 1.25²·2 ≈ 3.1 lookups) instead of 27 hash lookups. For every *occupied* cell
// the brick keeps N^D and the neighbourhood sums S1 = Σ N^D, S2 = Σ (N^D)² (Eq. 6-7), and I^D
// itself (Eq. 8) in a separate array, recomputed from the sums whenever they change: a point
// query then reads one double (its cache line holds 8 cells' I^D, not 4 cells' sums) and needs
// no square root or exponential. Empty cells hold zeros. A brick is released when its last
// voxel empties (indices are reused LIFO).
struct InformationMap::Impl {
  // Brick shape 8×8×2 cells: SLAM maps of terrain are wide and flat, so flat bricks waste
  // little memory on empty layers and keep the brick index small (cache resident).
  static constexpr int kXYBits = 3;  // 8 cells along x and y
  static constexpr int kZBits = 1;   // 2 cells along z
  static constexpr int kXYMask = (1 << kXYBits) - 1;
  static constexpr int kZMask = (1 << kZBits) - 1;
  static constexpr int kBrickCells = 1 << (2 * kXYBits + kZBits);

  struct Cell {
    std::int32_t count = 0;  // N^D
    std::int32_t s1 = 0;     // Σ N^D over the 27-neighbourhood (this voxel included)
    std::int64_t s2 = 0;     // Σ (N^D)² over the neighbourhood
  };
  struct Brick {
    std::array<Cell, kBrickCells> cells{};
    // I^D of each occupied cell (DistributionFromSums of its sums, bit for bit), 0 if empty.
    std::array<double, kBrickCells> distribution{};
    std::uint64_t key = 0;      // packed brick coordinates
    std::int32_t occupied = 0;  // cells with count > 0 (0: the brick is free)
  };
  struct Point {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    std::uint64_t voxel = 0;  // packed key
  };

  explicit Impl(const InformationMapOptions& o)
      : options(o), inverse_resolution(1.0 / o.resolution) {}

  static std::uint64_t BrickKey(int x, int y, int z) {
    return Pack(x >> kXYBits, y >> kXYBits, z >> kZBits);
  }
  static int Local(int x, int y, int z) {
    return (x & kXYMask) | ((y & kXYMask) << kXYBits) | ((z & kZMask) << (2 * kXYBits));
  }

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

  Brick* FindBrick(int x, int y, int z) {
    const std::uint32_t* index = brick_index.Find(BrickKey(x, y, z));
    return index == nullptr ? nullptr : &bricks[*index];
  }
  const Brick* FindBrick(int x, int y, int z) const {
    return const_cast<Impl*>(this)->FindBrick(x, y, z);
  }
  // The occupied cell at key k, or null.
  const Cell* FindCell(const VoxelKey& k) const {
    const Brick* b = FindBrick(k.x, k.y, k.z);
    if (b == nullptr) return nullptr;
    const Cell& c = b->cells[Local(k.x, k.y, k.z)];
    return c.count > 0 ? &c : nullptr;
  }
  // I^D at key k (0 for an empty voxel).
  double StoredDistribution(const VoxelKey& k) const {
    const Brick* b = FindBrick(k.x, k.y, k.z);
    return b == nullptr ? 0.0 : b->distribution[Local(k.x, k.y, k.z)];
  }

  Brick& GetOrCreateBrick(int x, int y, int z) {
    const std::uint64_t key = BrickKey(x, y, z);
    if (const std::uint32_t* index = brick_index.Find(key)) return bricks[*index];
    std::uint32_t index = 0;
    if (!free_bricks.empty()) {
      index = free_bricks.back();
      free_bricks.pop_back();
    } else {
      index = static_cast<std::uint32_t>(bricks.size());
      bricks.emplace_back();
    }
    bricks[index].key = key;
    brick_index.Insert(key, index);
    return bricks[index];
  }

  // Calls f(Cell&, double& distribution) for the in-range cells of the 3×3×3 neighbourhood of
  // (x, y, z) that lie in existing bricks (the up to 2×2×2 bricks are looked up once each).
  template <typename F>
  void ForEachNeighbourCell(int x, int y, int z, F&& f) {
    const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, kMaxKey);
    const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, kMaxKey);
    const int z0 = std::max(z - 1, 0), z1 = std::min(z + 1, kMaxKey);
    // Brick coordinate of the low end per axis; a neighbour uses brick "hi" iff its brick
    // coordinate differs from it.
    const int bx0 = x0 >> kXYBits, by0 = y0 >> kXYBits, bz0 = z0 >> kZBits;
    Brick* table[2][2][2] = {};
    for (int sz = 0; sz <= ((z1 >> kZBits) - bz0); ++sz) {
      for (int sy = 0; sy <= ((y1 >> kXYBits) - by0); ++sy) {
        for (int sx = 0; sx <= ((x1 >> kXYBits) - bx0); ++sx) {
          table[sz][sy][sx] =
              FindBrick((bx0 + sx) << kXYBits, (by0 + sy) << kXYBits, (bz0 + sz) << kZBits);
        }
      }
    }
    for (int nz = z0; nz <= z1; ++nz) {
      const int sz = (nz >> kZBits) - bz0;
      for (int ny = y0; ny <= y1; ++ny) {
        const int sy = (ny >> kXYBits) - by0;
        for (int nx = x0; nx <= x1; ++nx) {
          Brick* b = table[sz][sy][(nx >> kXYBits) - bx0];
          if (b != nullptr) {
            const int local = Local(nx, ny, nz);
            f(b->cells[local], b->distribution[local]);
          }
        }
      }
    }
  }

  // N^D of the voxel (x, y, z) changes by delta (±1): maintains S1/S2 of its occupied
  // neighbours, initialises the voxel's sums when it becomes occupied and clears it (and frees
  // its brick if that empties) when it becomes empty.
  void ChangeCount(std::uint64_t packed, int delta) {
    const VoxelKey k = Unpack(packed);
    const int x = k.x, y = k.y, z = k.z;
    Brick& brick = GetOrCreateBrick(x, y, z);  // may grow `bricks`: before any Cell pointer
    Cell& self = brick.cells[Local(x, y, z)];
    if (self.count == 0) {
      std::int64_t s1 = 0, s2 = 0;
      ForEachNeighbourCell(x, y, z, [&](const Cell& c, double) {
        s1 += c.count;
        s2 += static_cast<std::int64_t>(c.count) * c.count;
      });
      self.s1 = static_cast<std::int32_t>(s1);
      self.s2 = s2;
      ++brick.occupied;
      ++num_voxels;
      AddToColumn(k);
    }
    const std::int64_t old_count = self.count;
    const std::int64_t new_count = old_count + delta;
    const std::int64_t ds2 = new_count * new_count - old_count * old_count;
    self.count = static_cast<std::int32_t>(new_count);
    ForEachNeighbourCell(x, y, z, [&](Cell& c, double& distribution) {
      if (c.count > 0) {
        c.s1 += delta;
        c.s2 += ds2;
        distribution = DistributionFromSums(c.s1, c.s2);
      }
    });
    if (new_count == 0) {
      self = Cell{};
      brick.distribution[Local(x, y, z)] = 0.0;
      --num_voxels;
      RemoveFromColumn(k);
      if (--brick.occupied == 0) {
        brick_index.Erase(brick.key);
        free_bricks.push_back(static_cast<std::uint32_t>(&brick - bricks.data()));
      }
    }
  }

  void AddToColumn(const VoxelKey& k) {
    columns.Insert(PackColumn(k.x, k.y), {}).first->push_back(k.z);
  }
  void RemoveFromColumn(const VoxelKey& k) {
    const std::uint64_t column_key = PackColumn(k.x, k.y);
    std::vector<std::uint16_t>* column = columns.Find(column_key);
    auto it = std::find(column->begin(), column->end(), k.z);
    *it = column->back();
    column->pop_back();
    if (column->empty()) columns.Erase(column_key);
  }

  VoxelView View(const VoxelKey& key, const Cell& c) const {
    VoxelView view;
    view.key = key;
    view.center = CenterOf(key);
    view.count = c.count;
    view.distribution = DistributionFromSums(c.s1, c.s2);
    return view;
  }

  // Calls f(key, cell) for every occupied voxel: bricks in array order, cells x-fastest.
  template <typename F>
  void ForEachOccupied(F&& f) const {
    for (const Brick& b : bricks) {
      if (b.occupied == 0) continue;
      const VoxelKey base = Unpack(b.key);
      for (int i = 0; i < kBrickCells; ++i) {
        if (b.cells[i].count == 0) continue;
        const VoxelKey key{
            static_cast<std::uint16_t>((base.x << kXYBits) | (i & kXYMask)),
            static_cast<std::uint16_t>((base.y << kXYBits) | ((i >> kXYBits) & kXYMask)),
            static_cast<std::uint16_t>((base.z << kZBits) | (i >> (2 * kXYBits)))};
        f(key, b.cells[i]);
      }
    }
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
  internal::FlatHashMap<std::uint32_t> brick_index;  // packed brick key → index in bricks
  std::vector<Brick, internal::HugePageAllocator<Brick>> bricks;
  std::vector<std::uint32_t> free_bricks;  // indices of released bricks (reused LIFO)
  std::size_t num_voxels = 0;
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
  const std::uint64_t packed = Pack(*key);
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
  const std::uint64_t packed = Pack(*key);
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
  auto visit = [&](const VoxelKey& key, const Impl::Cell& c) {
    const Eigen::Vector3d p = impl_->CenterOf(key);
    if ((p - center).squaredNorm() <= r2) f(impl_->View(key, c));
  };
  const auto [x0, x1] = impl_->KeyRange(center.x(), radius);
  const auto [y0, y1] = impl_->KeyRange(center.y(), radius);
  const auto [z0, z1] = impl_->KeyRange(center.z(), radius);
  // Walk the box (one look-up per brick it overlaps, then its cells) or scan every stored
  // brick, whichever visits fewer cells; a look-up costs about as much as checking
  // kLookupCostInCells cells. (Comparing box cells with occupied voxels instead scanned a whole
  // one-layer 1e5-voxel map for a 10 m ball: 3.5x slower than the box.)
  constexpr double kLookupCostInCells = 16.0;
  constexpr int kXYB = Impl::kXYBits, kZB = Impl::kZBits;
  const double box_cells = double(x1 - x0 + 1) * double(y1 - y0 + 1) * double(z1 - z0 + 1);
  const double box_bricks = double((x1 >> kXYB) - (x0 >> kXYB) + 1) *
                            double((y1 >> kXYB) - (y0 >> kXYB) + 1) *
                            double((z1 >> kZB) - (z0 >> kZB) + 1);
  const double stored_cells = double(impl_->bricks.size()) * Impl::kBrickCells;
  if (box_bricks * kLookupCostInCells + box_cells > stored_cells) {
    impl_->ForEachOccupied(visit);
    return;
  }
  constexpr int kXY = Impl::kXYBits, kZ = Impl::kZBits;
  // Bricks overlapping the box (each looked up once), then their cells inside the box.
  for (int bz = z0 >> kZ; bz <= z1 >> kZ; ++bz) {
    for (int by = y0 >> kXY; by <= y1 >> kXY; ++by) {
      for (int bx = x0 >> kXY; bx <= x1 >> kXY; ++bx) {
        const Impl::Brick* b = impl_->FindBrick(bx << kXY, by << kXY, bz << kZ);
        if (b == nullptr) continue;
        const int cz0 = std::max(z0, bz << kZ), cz1 = std::min(z1, (bz << kZ) | Impl::kZMask);
        const int cy0 = std::max(y0, by << kXY), cy1 = std::min(y1, (by << kXY) | Impl::kXYMask);
        const int cx0 = std::max(x0, bx << kXY), cx1 = std::min(x1, (bx << kXY) | Impl::kXYMask);
        for (int z = cz0; z <= cz1; ++z) {
          for (int y = cy0; y <= cy1; ++y) {
            for (int x = cx0; x <= cx1; ++x) {
              const Impl::Cell& c = b->cells[Impl::Local(x, y, z)];
              if (c.count == 0) continue;
              visit(VoxelKey{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                             static_cast<std::uint16_t>(z)},
                    c);
            }
          }
        }
      }
    }
  }
}

void InformationMap::ForEachVoxel(const std::function<void(const VoxelView&)>& f) const {
  impl_->ForEachOccupied([&](const VoxelKey& key, const Impl::Cell& c) { f(impl_->View(key, c)); });
}

std::span<const std::uint16_t> InformationMap::ColumnKeys(std::uint16_t kx,
                                                          std::uint16_t ky) const {
  const std::vector<std::uint16_t>* column = impl_->columns.Find(PackColumn(kx, ky));
  if (column == nullptr) return {};
  return {column->data(), column->size()};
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
  if (box_columns > static_cast<double>(impl_->num_voxels)) {
    impl_->ForEachOccupied([&](const VoxelKey& k, const Impl::Cell&) { consider(k.x, k.y, k.z); });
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

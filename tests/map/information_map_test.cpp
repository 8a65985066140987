// Tests of InformationMap (paper Eq. 6-9): OctoMap key layout, exact counts and I^D under
// random insert/move/remove sequences against an independent brute-force recomputation,
// closed-form cases, Eq. 9, queries and error handling.
#include "vantage/map/information_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace vantage {
namespace {

using Cell = std::tuple<int, int, int>;

// Independent reference: counts per cell and Eq. 6-8 evaluated directly (two-pass std).
class BruteForceMap {
 public:
  explicit BruteForceMap(double resolution) : resolution_(resolution) {}

  void Set(PointId id, const Eigen::Vector3d& p) { points_[id] = p; }
  void Erase(PointId id) { points_.erase(id); }

  std::map<Cell, int> Counts() const {
    std::map<Cell, int> counts;
    const double inverse = 1.0 / resolution_;  // octomap's coordToKey arithmetic
    for (const auto& [id, p] : points_) {
      const Cell c{static_cast<int>(std::floor(p.x() * inverse)),
                   static_cast<int>(std::floor(p.y() * inverse)),
                   static_cast<int>(std::floor(p.z() * inverse))};
      ++counts[c];
    }
    return counts;
  }

  static double Distribution(const std::map<Cell, int>& counts, const Cell& c) {
    std::vector<double> n;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = counts.find({std::get<0>(c) + dx, std::get<1>(c) + dy, std::get<2>(c) + dz});
          n.push_back(it == counts.end() ? 0.0 : it->second);
        }
      }
    }
    double mean = 0.0;
    for (double v : n) mean += v;
    mean /= static_cast<double>(n.size());
    double var = 0.0;
    for (double v : n) var += (v - mean) * (v - mean);
    var /= static_cast<double>(n.size());
    return mean * (1.0 + std::exp(-std::sqrt(var)));
  }

  std::size_t size() const { return points_.size(); }

 private:
  double resolution_;
  std::map<PointId, Eigen::Vector3d> points_;
};

VoxelKey KeyOfCell(const Cell& c) {
  return {static_cast<std::uint16_t>(std::get<0>(c) + kVoxelKeyOffset),
          static_cast<std::uint16_t>(std::get<1>(c) + kVoxelKeyOffset),
          static_cast<std::uint16_t>(std::get<2>(c) + kVoxelKeyOffset)};
}

InformationMap MakeMap(double resolution = 0.4) {
  InformationMapOptions options;
  options.resolution = resolution;
  StatusOr<InformationMap> map = InformationMap::Create(options);
  EXPECT_TRUE(map.ok()) << map.status().ToString();
  return std::move(map).value();
}

void ExpectMatchesBruteForce(const InformationMap& map, const BruteForceMap& reference) {
  const std::map<Cell, int> counts = reference.Counts();
  ASSERT_EQ(map.num_points(), reference.size());
  ASSERT_EQ(map.num_voxels(), counts.size());
  for (const auto& [cell, count] : counts) {
    const VoxelKey key = KeyOfCell(cell);
    ASSERT_EQ(map.Count(key), count);
    ASSERT_NEAR(map.Distribution(key), BruteForceMap::Distribution(counts, cell), 1e-12);
    const Eigen::Vector3d camera(0.3, -0.2, 1.5);
    ASSERT_DOUBLE_EQ(map.Weighted(camera, key), map.Distribution(key) * map.Fisher(camera, key));
    // Empty neighbours (including cells emptied by removals and moves) read as empty.
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{std::get<0>(cell) + dx, std::get<1>(cell) + dy, std::get<2>(cell) + dz};
          if (counts.count(n) != 0) continue;
          const VoxelKey nk = KeyOfCell(n);
          ASSERT_EQ(map.Count(nk), 0);
          ASSERT_EQ(map.Distribution(nk), 0.0);
          ASSERT_EQ(map.Weighted(camera, nk), 0.0);
        }
      }
    }
  }
  std::set<std::uint64_t> seen;
  map.ForEachVoxel([&](const VoxelView& v) {
    const Cell cell{v.key.x - kVoxelKeyOffset, v.key.y - kVoxelKeyOffset,
                    v.key.z - kVoxelKeyOffset};
    auto it = counts.find(cell);
    ASSERT_NE(it, counts.end());
    EXPECT_EQ(v.count, it->second);
    EXPECT_NEAR(v.distribution, BruteForceMap::Distribution(counts, cell), 1e-12);
    seen.insert((std::uint64_t{v.key.x} << 32) | (std::uint64_t{v.key.y} << 16) | v.key.z);
  });
  EXPECT_EQ(seen.size(), counts.size());
}

TEST(InformationMapKey, MatchesOctomapCoordToKey) {
  for (double resolution : {0.4, 0.1, 0.05, 1.0, 0.3}) {
    const InformationMap map = MakeMap(resolution);
    octomap::OcTree tree(resolution);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-50.0, 50.0);
    std::vector<double> coords;
    for (int i = 0; i < 2000; ++i) coords.push_back(u(rng));
    for (int k = -100; k <= 100; ++k) coords.push_back(k * resolution);  // cell boundaries
    for (double c : coords) {
      const Eigen::Vector3d p(c, -c, 0.5 * c);
      const std::optional<VoxelKey> key = map.KeyOf(p);
      octomap::OcTreeKey expected;
      ASSERT_TRUE(tree.coordToKeyChecked(p.x(), p.y(), p.z(), expected));
      ASSERT_TRUE(key.has_value());
      EXPECT_EQ(key->x, expected[0]) << c;
      EXPECT_EQ(key->y, expected[1]) << c;
      EXPECT_EQ(key->z, expected[2]) << c;
      const Eigen::Vector3d center = map.CenterOf(*key);
      EXPECT_DOUBLE_EQ(center.x(), tree.keyToCoord(expected[0]));
      EXPECT_DOUBLE_EQ(center.y(), tree.keyToCoord(expected[1]));
      EXPECT_DOUBLE_EQ(center.z(), tree.keyToCoord(expected[2]));
    }
  }
}

TEST(InformationMapKey, RangeLimitsMatchOctomap) {
  const InformationMap map = MakeMap(0.4);
  octomap::OcTree tree(0.4);
  octomap::OcTreeKey key;
  // The key range is [−2^15, 2^15) cells: ±13107.2 m at 0.4 m.
  for (double c : {13107.1, 13107.3, -13107.1, -13107.3, 1e9, -1e9}) {
    const bool octomap_ok = tree.coordToKeyChecked(c, 0.0, 0.0, key);
    EXPECT_EQ(map.KeyOf({c, 0.0, 0.0}).has_value(), octomap_ok) << c;
  }
  EXPECT_FALSE(map.KeyOf({NAN, 0.0, 0.0}).has_value());
  EXPECT_FALSE(map.KeyOf({0.0, INFINITY, 0.0}).has_value());
}

TEST(InformationMap, SingleVoxelClosedForm) {
  InformationMap map = MakeMap();
  for (int k = 1; k <= 9; ++k) {
    ASSERT_TRUE(map.Insert(k, {0.1 + 0.01 * k, 0.2, 0.3}).ok());
    const VoxelKey key = *map.KeyOf({0.1, 0.2, 0.3});
    const double mu = k / 27.0;
    const double sigma = std::sqrt(k * k / 27.0 - mu * mu);
    EXPECT_EQ(map.Count(key), k);
    EXPECT_NEAR(map.Distribution(key), mu * (1.0 + std::exp(-sigma)), 1e-12);
  }
  EXPECT_EQ(map.num_voxels(), 1u);
}

TEST(InformationMap, UniformBlockHasZeroStd) {
  // A 3×3×3 block with 2 points per voxel: the centre's neighbourhood is uniform, σ = 0,
  // I^D = 2·(1 + 1) = 4.
  InformationMap map = MakeMap(1.0);
  PointId id = 0;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        for (int n = 0; n < 2; ++n) ASSERT_TRUE(map.Insert(id++, {x + 0.5, y + 0.5, z + 0.5}).ok());
  EXPECT_NEAR(map.Distribution(*map.KeyOf({1.5, 1.5, 1.5})), 4.0, 1e-12);
}

// Spread 2 m: dense, many points per voxel and many brick-boundary crossings; spread 20 m:
// sparse, so storage bricks empty and are released and reused often.
class RandomUpdates : public ::testing::TestWithParam<double> {};

TEST_P(RandomUpdates, MatchBruteForce) {
  InformationMap map = MakeMap(0.4);
  BruteForceMap reference(0.4);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-GetParam(), GetParam());
  std::uniform_int_distribution<int> op(0, 9);
  std::vector<PointId> live;
  PointId next_id = 1000;
  for (int step = 0; step < 6000; ++step) {
    const int o = op(rng);
    if (o < 5 || live.empty()) {
      const Eigen::Vector3d p(u(rng), u(rng), 0.3 * u(rng));
      ASSERT_TRUE(map.Insert(next_id, p).ok());
      reference.Set(next_id, p);
      live.push_back(next_id++);
    } else if (o < 8) {
      const PointId id = live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng)];
      const Eigen::Vector3d p(u(rng), u(rng), 0.3 * u(rng));
      ASSERT_TRUE(map.Move(id, p).ok());
      reference.Set(id, p);
      EXPECT_EQ(*map.PointPosition(id), p);
    } else {
      const std::size_t i = std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng);
      ASSERT_TRUE(map.Remove(live[i]).ok());
      reference.Erase(live[i]);
      live[i] = live.back();
      live.pop_back();
    }
    if (step % 500 == 0) ExpectMatchesBruteForce(map, reference);
  }
  ExpectMatchesBruteForce(map, reference);
  // Remove everything: the map must be empty again.
  for (PointId id : live) ASSERT_TRUE(map.Remove(id).ok());
  EXPECT_EQ(map.num_points(), 0u);
  EXPECT_EQ(map.num_voxels(), 0u);
}
INSTANTIATE_TEST_SUITE_P(InformationMap, RandomUpdates, ::testing::Values(2.0, 20.0));

TEST(InformationMap, SmallMovesWithinAVoxelKeepCounts) {
  InformationMap map = MakeMap(0.4);
  ASSERT_TRUE(map.Insert(1, {0.1, 0.1, 0.1}).ok());
  ASSERT_TRUE(map.Move(1, {0.2, 0.3, 0.35}).ok());
  EXPECT_EQ(map.Count(*map.KeyOf({0.1, 0.1, 0.1})), 1);
  EXPECT_EQ(*map.PointPosition(1), Eigen::Vector3d(0.2, 0.3, 0.35));
  ASSERT_TRUE(map.Move(1, {0.5, 0.3, 0.35}).ok());
  EXPECT_EQ(map.Count(*map.KeyOf({0.1, 0.1, 0.1})), 0);
  EXPECT_EQ(map.Count(*map.KeyOf({0.5, 0.3, 0.35})), 1);
  EXPECT_EQ(map.num_voxels(), 1u);
}

TEST(InformationMap, FusedInformationIsTheProductEq9) {
  InformationMap map = MakeMap(0.4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (PointId id = 0; id < 500; ++id)
    ASSERT_TRUE(map.Insert(id, {u(rng), u(rng), 0.2 * u(rng)}).ok());
  const Eigen::Vector3d camera(0.3, -0.2, 1.5);
  map.ForEachVoxel([&](const VoxelView& v) {
    const double fisher = FisherInformation(map.options().fisher, camera, v.center);
    EXPECT_DOUBLE_EQ(map.Fisher(camera, v.key), fisher);
    EXPECT_DOUBLE_EQ(map.Weighted(camera, v.key), v.distribution * fisher);
    EXPECT_DOUBLE_EQ(map.Layer(InformationLayer::kFisher, camera, v.key), fisher);
    EXPECT_DOUBLE_EQ(map.Layer(InformationLayer::kDistribution, camera, v.key), v.distribution);
    EXPECT_DOUBLE_EQ(map.Layer(InformationLayer::kWeighted, camera, v.key),
                     v.distribution * fisher);
  });
  // Empty voxels carry no distribution (the layers live on occupied voxels).
  const VoxelKey empty = *map.KeyOf({100.0, 100.0, 100.0});
  EXPECT_EQ(map.Distribution(empty), 0.0);
  EXPECT_EQ(map.Weighted(camera, empty), 0.0);
}

TEST(InformationMap, ForEachVoxelWithinMatchesBruteForce) {
  InformationMap map = MakeMap(0.4);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (PointId id = 0; id < 3000; ++id)
    ASSERT_TRUE(map.Insert(id, {u(rng), u(rng), 0.3 * u(rng)}).ok());
  std::vector<VoxelView> all;
  map.ForEachVoxel([&](const VoxelView& v) { all.push_back(v); });
  const Eigen::Vector3d camera(0.5, 0.5, 1.5);
  for (double radius : {0.0, 0.3, 0.8, 1.7, 50.0}) {  // 50 m: the all-voxel code path
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Vector3d center(u(rng), u(rng), 0.2 * u(rng));
      std::set<std::tuple<int, int, int>> expected, got;
      for (const VoxelView& v : all) {
        if ((v.center - center).norm() <= radius) expected.insert({v.key.x, v.key.y, v.key.z});
      }
      map.ForEachVoxelWithin(center, radius, [&](const VoxelView& v) {
        EXPECT_TRUE(got.insert({v.key.x, v.key.y, v.key.z}).second) << "visited twice";
        EXPECT_EQ(v.count, map.Count(v.key));
        EXPECT_DOUBLE_EQ(v.distribution, map.Distribution(v.key));
        EXPECT_DOUBLE_EQ(map.Weighted(camera, v), map.Weighted(camera, v.key));
      });
      EXPECT_EQ(got, expected) << "radius " << radius;
    }
  }
  int calls = 0;
  map.ForEachVoxelWithin({NAN, 0, 0}, 1.0, [&](const VoxelView&) { ++calls; });
  map.ForEachVoxelWithin({0, 0, 0}, -1.0, [&](const VoxelView&) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(InformationMap, SurfaceHeightMatchesBruteForce) {
  InformationMap map = MakeMap(0.4);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<PointId> ids;
  for (PointId id = 0; id < 800; ++id) {
    ASSERT_TRUE(map.Insert(id, {u(rng), u(rng), 0.5 * u(rng)}).ok());
    ids.push_back(id);
  }
  for (PointId id = 0; id < 800; id += 3) ASSERT_TRUE(map.Remove(id).ok());  // exercise removal
  for (double radius : {0.0, 0.5, 1.2, 30.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double x = u(rng), y = u(rng);
      std::optional<double> expected;
      map.ForEachVoxel([&](const VoxelView& v) {
        if (std::hypot(v.center.x() - x, v.center.y() - y) <= radius &&
            (!expected || v.center.z() > *expected)) {
          expected = v.center.z();
        }
      });
      const std::optional<double> got = map.SurfaceHeight(x, y, radius);
      ASSERT_EQ(got.has_value(), expected.has_value()) << radius;
      if (got) {
        EXPECT_DOUBLE_EQ(*got, *expected);
      }
    }
  }
  EXPECT_FALSE(map.SurfaceHeight(NAN, 0.0, 1.0).has_value());
  EXPECT_FALSE(map.SurfaceHeight(100.0, 100.0, 1.0).has_value());
}

TEST(InformationMap, ColumnKeysListTheOccupiedVoxelsOfAColumn) {
  InformationMap map = MakeMap(0.4);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (PointId id = 0; id < 600; ++id)
    ASSERT_TRUE(map.Insert(id, {u(rng), u(rng), 2 * u(rng)}).ok());
  for (PointId id = 0; id < 600; id += 4) ASSERT_TRUE(map.Remove(id).ok());
  for (PointId id = 1; id < 600; id += 7) {
    if (id % 4 == 0) continue;  // removed above
    ASSERT_TRUE(map.Move(id, {u(rng), u(rng), u(rng)}).ok());
  }
  std::map<std::pair<int, int>, std::vector<int>> expected;
  map.ForEachVoxel([&](const VoxelView& v) { expected[{v.key.x, v.key.y}].push_back(v.key.z); });
  ASSERT_GT(expected.size(), 20u);
  for (auto& [xy, zs] : expected) {
    const auto span =
        map.ColumnKeys(static_cast<std::uint16_t>(xy.first), static_cast<std::uint16_t>(xy.second));
    std::vector<int> got(span.begin(), span.end());
    std::sort(got.begin(), got.end());
    std::sort(zs.begin(), zs.end());
    EXPECT_EQ(got, zs);
  }
  const VoxelKey far = *map.KeyOf({50.0, 50.0, 0.0});
  EXPECT_TRUE(map.ColumnKeys(far.x, far.y).empty());
  map.Clear();
  EXPECT_TRUE(
      map.ColumnKeys(expected.begin()->first.first, expected.begin()->first.second).empty());
}

TEST(InformationMap, DeterministicIterationOrder) {
  auto run = [] {
    InformationMap map = MakeMap(0.4);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (PointId id = 0; id < 1000; ++id)
      EXPECT_TRUE(map.Insert(id, {u(rng), u(rng), u(rng)}).ok());
    for (PointId id = 0; id < 1000; id += 4) EXPECT_TRUE(map.Remove(id).ok());
    std::vector<std::tuple<int, int, int, int>> order;
    map.ForEachVoxel(
        [&](const VoxelView& v) { order.emplace_back(v.key.x, v.key.y, v.key.z, v.count); });
    return order;
  };
  EXPECT_EQ(run(), run());
}

TEST(InformationMap, RejectsInvalidInputAndStaysUnchanged) {
  InformationMap map = MakeMap(0.4);
  ASSERT_TRUE(map.Insert(7, {1.0, 1.0, 1.0}).ok());
  const VoxelKey key = *map.KeyOf({1.0, 1.0, 1.0});
  const double distribution = map.Distribution(key);

  Status s = map.Insert(7, {2.0, 2.0, 2.0});
  EXPECT_EQ(s.code(), StatusCode::kAlreadyExists);
  EXPECT_NE(s.message().find("7"), std::string::npos);
  s = map.Insert(8, {NAN, 0.0, 0.0});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("8"), std::string::npos);
  EXPECT_EQ(map.Insert(9, {1e7, 0.0, 0.0}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(map.Move(7, {INFINITY, 0.0, 0.0}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(map.Move(99, {0.0, 0.0, 0.0}).code(), StatusCode::kNotFound);
  EXPECT_EQ(map.Remove(99).code(), StatusCode::kNotFound);

  EXPECT_EQ(map.num_points(), 1u);
  EXPECT_EQ(map.num_voxels(), 1u);
  EXPECT_EQ(map.Count(key), 1);
  EXPECT_EQ(map.Distribution(key), distribution);
  EXPECT_EQ(*map.PointPosition(7), Eigen::Vector3d(1.0, 1.0, 1.0));
  EXPECT_FALSE(map.PointPosition(8).has_value());
}

TEST(InformationMap, CreateValidatesOptions) {
  for (double resolution : {0.0, -0.4, std::nan(""), HUGE_VAL}) {
    InformationMapOptions options;
    options.resolution = resolution;
    const StatusOr<InformationMap> map = InformationMap::Create(options);
    ASSERT_FALSE(map.ok());
    EXPECT_EQ(map.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(map.status().message().find("resolution"), std::string::npos);
  }
  InformationMapOptions options;
  options.fisher.bearing_sigma = -1.0;
  const StatusOr<InformationMap> map = InformationMap::Create(options);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.status().message().find("bearing_sigma"), std::string::npos);
}

TEST(InformationMap, ExtremeIdsAndClear) {
  InformationMap map = MakeMap(0.4);
  const PointId max_id = ~PointId{0};
  ASSERT_TRUE(map.Insert(max_id, {0.0, 0.0, 0.0}).ok());
  ASSERT_TRUE(map.Insert(0, {0.0, 0.0, 0.1}).ok());
  EXPECT_EQ(map.Insert(max_id, {1.0, 0.0, 0.0}).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(map.num_points(), 2u);
  ASSERT_TRUE(map.Move(max_id, {1.0, 0.0, 0.0}).ok());
  EXPECT_EQ(map.num_voxels(), 2u);
  ASSERT_TRUE(map.Remove(max_id).ok());
  EXPECT_EQ(map.num_points(), 1u);
  map.Clear();
  EXPECT_EQ(map.num_points(), 0u);
  EXPECT_EQ(map.num_voxels(), 0u);
  EXPECT_EQ(map.Count(*map.KeyOf({0.0, 0.0, 0.1})), 0);
  ASSERT_TRUE(map.Insert(0, {0.0, 0.0, 0.1}).ok());
  EXPECT_EQ(map.num_voxels(), 1u);
}

TEST(InformationMap, KeyRangeBoundaryVoxelsHaveTruncatedNeighbourhoods) {
  // A voxel at the edge of the key range: out-of-range neighbours count as empty.
  InformationMap map = MakeMap(1.0);
  const Eigen::Vector3d corner(-32768 + 0.5, -32768 + 0.5, -32768 + 0.5);
  ASSERT_TRUE(map.Insert(1, corner).ok());
  ASSERT_TRUE(map.Insert(2, corner + Eigen::Vector3d(1, 0, 0)).ok());
  const VoxelKey key = *map.KeyOf(corner);
  EXPECT_EQ(key.x, 0);
  const double mu = 2.0 / 27.0;
  const double sigma = std::sqrt(2.0 / 27.0 - mu * mu);
  EXPECT_NEAR(map.Distribution(key), mu * (1.0 + std::exp(-sigma)), 1e-12);
}

}  // namespace
}  // namespace vantage

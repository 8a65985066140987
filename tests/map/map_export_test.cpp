// Export round trips: .ot heat maps read back with OctoMap's own reader, CSV parsed back.
#include "vantage/map/map_export.h"

#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <tuple>

namespace vantage {
namespace {

constexpr double kColorQuantum = 1.0 / (4.0 * 255.0);  // HeatValue resolution

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("vantage_map_export_" + name + "_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir;
}

InformationMap MakeMap() {
  StatusOr<InformationMap> map = InformationMap::Create(InformationMapOptions{});
  EXPECT_TRUE(map.ok());
  InformationMap m = std::move(map).value();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  PointId id = 0;
  for (; id < 400; ++id) EXPECT_TRUE(m.Insert(id, {u(rng), u(rng), 0.2 * u(rng)}).ok());
  // An aligned 2×2×2 block of identical voxels: identical colours, which OctoMap could prune
  // into one inner node; the export must keep the leaves.
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        for (int n = 0; n < 3; ++n)
          EXPECT_TRUE(m.Insert(id++, {10.5 + 0.4 * x, 10.5 + 0.4 * y, 10.5 + 0.4 * z}).ok());
  return m;
}

TEST(HeatColor, InverseAndEndpoints) {
  EXPECT_EQ(HeatColor(0.0), (Rgb{0, 0, 255}));
  EXPECT_EQ(HeatColor(1.0), (Rgb{255, 0, 0}));
  EXPECT_EQ(HeatColor(0.5), (Rgb{0, 255, 0}));
  EXPECT_EQ(HeatColor(std::nan("")), HeatColor(0.0));
  EXPECT_EQ(HeatColor(7.0), HeatColor(1.0));
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    EXPECT_NEAR(HeatValue(HeatColor(t)), t, kColorQuantum) << t;
  }
}

TEST(LayerOcTree, RoundTripThroughOctomapReader) {
  const InformationMap map = MakeMap();
  const Eigen::Vector3d camera(0.5, 0.5, 1.5);
  const std::filesystem::path dir = TempDir("ot");
  for (InformationLayer layer :
       {InformationLayer::kFisher, InformationLayer::kDistribution, InformationLayer::kWeighted}) {
    const std::string path = (dir / (std::string(vantage::Name(layer)) + ".ot")).string();
    LayerExportSummary summary;
    ASSERT_TRUE(WriteLayerOcTree(map, layer, camera, path, &summary).ok());
    EXPECT_EQ(summary.num_voxels, map.num_voxels());
    EXPECT_LT(summary.min_value, summary.max_value);

    std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
    ASSERT_NE(read, nullptr);
    auto* tree = dynamic_cast<octomap::ColorOcTree*>(read.get());
    ASSERT_NE(tree, nullptr) << read->getTreeType();
    EXPECT_DOUBLE_EQ(tree->getResolution(), map.resolution());

    std::size_t leaves = 0;
    for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
      ++leaves;
      ASSERT_EQ(it.getDepth(), tree->getTreeDepth()) << "pruned leaf";
      const octomap::OcTreeKey k = it.getKey();
      const VoxelKey key{k[0], k[1], k[2]};
      ASSERT_GT(map.Count(key), 0) << "leaf at an empty voxel";
      EXPECT_TRUE(tree->isNodeOccupied(*it));
      const Eigen::Vector3d center = map.CenterOf(key);
      EXPECT_NEAR(it.getX(), center.x(), 1e-5);
      EXPECT_NEAR(it.getY(), center.y(), 1e-5);
      EXPECT_NEAR(it.getZ(), center.z(), 1e-5);
      const octomap::ColorOcTreeNode::Color c = it->getColor();
      const double expected = (map.Layer(layer, camera, key) - summary.min_value) /
                              (summary.max_value - summary.min_value);
      EXPECT_NEAR(HeatValue({c.r, c.g, c.b}), expected, kColorQuantum);
    }
    EXPECT_EQ(leaves, map.num_voxels());
  }
  std::filesystem::remove_all(dir);
}

TEST(LayerOcTree, ColourOrderingFollowsValues) {
  const InformationMap map = MakeMap();
  const Eigen::Vector3d camera(0.0, 0.0, 2.0);
  const std::filesystem::path dir = TempDir("order");
  const std::string path = (dir / "weighted.ot").string();
  ASSERT_TRUE(WriteLayerOcTree(map, InformationLayer::kWeighted, camera, path).ok());
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
  auto* tree = dynamic_cast<octomap::ColorOcTree*>(read.get());
  ASSERT_NE(tree, nullptr);
  std::vector<std::pair<double, double>> value_and_heat;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getKey();
    const octomap::ColorOcTreeNode::Color c = it->getColor();
    value_and_heat.emplace_back(map.Weighted(camera, VoxelKey{k[0], k[1], k[2]}),
                                HeatValue({c.r, c.g, c.b}));
  }
  std::sort(value_and_heat.begin(), value_and_heat.end());
  for (std::size_t i = 1; i < value_and_heat.size(); ++i) {
    EXPECT_GE(value_and_heat[i].second, value_and_heat[i - 1].second - kColorQuantum);
  }
  EXPECT_EQ(HeatColor(value_and_heat.front().second), HeatColor(0.0));
  EXPECT_EQ(HeatColor(value_and_heat.back().second), HeatColor(1.0));
  std::filesystem::remove_all(dir);
}

TEST(LayersCsv, RoundTrip) {
  const InformationMap map = MakeMap();
  const Eigen::Vector3d camera(1.0, -1.0, 1.2);
  const std::filesystem::path dir = TempDir("csv");
  const std::string path = (dir / "layers.csv").string();
  ASSERT_TRUE(WriteLayersCsv(map, camera, path).ok());
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "x,y,z,count,fisher,distribution,weighted");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double x, y, z, fisher, distribution, weighted;
    int count;
    ASSERT_TRUE(row >> x >> y >> z >> count >> fisher >> distribution >> weighted) << line;
    const VoxelKey key = *map.KeyOf({x, y, z});
    EXPECT_EQ(map.CenterOf(key), Eigen::Vector3d(x, y, z));
    EXPECT_EQ(count, map.Count(key));
    EXPECT_EQ(fisher, map.Fisher(camera, key));
    EXPECT_EQ(distribution, map.Distribution(key));
    EXPECT_EQ(weighted, map.Weighted(camera, key));
  }
  EXPECT_EQ(rows, map.num_voxels());
  std::filesystem::remove_all(dir);
}

TEST(Export, IoErrorsNameTheFile) {
  const InformationMap map = MakeMap();
  const std::string bad = "/nonexistent_dir_for_vantage_tests/layer.ot";
  Status s = WriteLayerOcTree(map, InformationLayer::kFisher, {0, 0, 1}, bad);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find(bad), std::string::npos);
  const std::string bad_csv = "/nonexistent_dir_for_vantage_tests/layers.csv";
  s = WriteLayersCsv(map, {0, 0, 1}, bad_csv);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(s.message().find(bad_csv), std::string::npos);
  EXPECT_EQ(WriteLayersCsv(map, {NAN, 0, 1}, "unused.csv").code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace vantage

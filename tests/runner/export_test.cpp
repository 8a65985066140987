// export: one short run; every artifact exists and parses.
#include "vantage/experiments/export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vantage/experiments/experiment.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("vantage_export_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Export, AllArtifactsExistAndParse) {
  StatusOr<Config> c =
      LoadExperimentConfig("sim2", {"planner.name=rsdt", "experiment.max_time=2.0"});
  ASSERT_TRUE(c.ok());
  const fs::path out = TempDir("all");
  ExportOptions o;
  o.out_dir = out.string();
  StatusOr<ExportSummary> s = ExportRun(*c, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->record.outcome, RunOutcome::kOk) << s->record.message;
  for (const char* f : {"estimate_tum.txt", "ground_truth_tum.txt", "gimbal.csv", "planning.csv",
                        "landing_points.csv", "frames.csv", "config.yaml", "record.json", "map_fisher.ot",
                        "map_distribution.ot", "map_weighted.ot", "map_layers.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / ".export-staging"));
  EXPECT_EQ(s->files.size(), 12u);

  StatusOr<StampedTrajectory> est = ReadTumTrajectory((out / "estimate_tum.txt").string());
  StatusOr<StampedTrajectory> gt = ReadTumTrajectory((out / "ground_truth_tum.txt").string());
  ASSERT_TRUE(est.ok() && gt.ok());
  EXPECT_EQ(est->size(), gt->size());
  EXPECT_GT(est->size(), 10u);
  EXPECT_EQ(est->timestamps, gt->timestamps);

  const std::vector<std::string> gimbal = Lines(out / "gimbal.csv");
  ASSERT_GT(gimbal.size(), 5u);
  EXPECT_EQ(gimbal[0], "time,distance,commanded_yaw,yaw,pitch");
  const std::vector<std::string> planning = Lines(out / "planning.csv");
  EXPECT_EQ(planning[0], "planning_time_s,objective");
  EXPECT_EQ(planning.size(), gimbal.size());  // one row per planning cycle in both

  // Layers CSV: one row per occupied voxel, as many as the record's map has voxels or fewer
  // points; each row parses into 7 finite numbers.
  const std::vector<std::string> layers = Lines(out / "map_layers.csv");
  ASSERT_GT(layers.size(), 10u);
  EXPECT_EQ(layers[0], "x,y,z,count,fisher,distribution,weighted");
  int point_count = 0;
  for (size_t i = 1; i < layers.size(); ++i) {
    std::istringstream ss(layers[i]);
    double v[7];
    char comma = 0;
    ss >> v[0];
    for (int k = 1; k < 7; ++k) ss >> comma >> v[k];
    ASSERT_FALSE(ss.fail()) << layers[i];
    for (double x : v) EXPECT_TRUE(std::isfinite(x)) << layers[i];
    point_count += static_cast<int>(v[3]);
  }
  EXPECT_EQ(point_count, static_cast<int>(s->record.metrics.at("map_points")));

  // OctoMap .ot files: the ColorOcTree header OctoMap writes (octovis reads them).
  for (const char* f : {"map_fisher.ot", "map_distribution.ot", "map_weighted.ot"}) {
    const std::vector<std::string> head = Lines(out / f);
    ASSERT_GE(head.size(), 2u) << f;
    EXPECT_EQ(head[0].rfind("# Octomap OcTree file", 0), 0u) << f << ": " << head[0];
    bool color = false;
    for (size_t i = 0; i < std::min<size_t>(head.size(), 6); ++i)
      color |= head[i] == "id ColorOcTree";
    EXPECT_TRUE(color) << f;
  }
  fs::remove_all(out);
}

TEST(Export, ABadPlannerLeavesNothingBehind) {
  StatusOr<Config> c = LoadExperimentConfig("sim2", {"planner.name=astar"});
  ASSERT_TRUE(c.ok());
  const fs::path out = TempDir("bad");
  ExportOptions o;
  o.out_dir = out.string();
  StatusOr<ExportSummary> s = ExportRun(*c, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("planner.name"), std::string::npos) << s.status().message();
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vantage

// map-eval (Fig. 7): three layers on a shortened mapping-evaluation run; determinism per seed.
#include "vantage/experiments/map_eval.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vantage/experiments/experiment.h"

namespace vantage {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("vantage_map_eval_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Config ShortConfig() {
  StatusOr<Config> c = LoadExperimentConfig("mapping_eval", {"experiment.max_time=1.5"});
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return *c;
}

TEST(MapEval, ThreeLayersGiveThreeRowsAndLandingPoints) {
  const fs::path out = TempDir("three");
  MapEvalOptions o;
  o.seeds = 1;
  o.out_dir = out.string();
  StatusOr<MapEvalResult> r = RunMapEval(ShortConfig(), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->records.size(), 3u);
  for (const RunRecord& rec : r->records) {
    EXPECT_NE(rec.outcome, RunOutcome::kError) << rec.run_id << ": " << rec.message;
    EXPECT_EQ(rec.params.at("planner.name"), "rsdt");
  }
  // Table: header, separator, one row per layer, in the order of map_eval.layers.
  std::istringstream table(r->table);
  std::vector<std::string> lines;
  for (std::string line; std::getline(table, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 5u) << r->table;
  EXPECT_NE(lines[2].find("fisher"), std::string::npos) << r->table;
  EXPECT_NE(lines[3].find("distribution"), std::string::npos) << r->table;
  EXPECT_NE(lines[4].find("weighted"), std::string::npos) << r->table;

  const std::string csv = ReadAll(out / "landing_points.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "layer,seed,time,x,y,z");
  std::map<std::string, int> per_layer;
  for (const LandingPointRow& p : r->landing_points) ++per_layer[p.layer];
  EXPECT_EQ(per_layer.size(), 3u);
  // 1.5 s at 5 Hz planning: about 7 cycles per run.
  for (const auto& [layer, n] : per_layer) EXPECT_GE(n, 5) << layer;
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')),
            r->landing_points.size() + 1);
  fs::remove_all(out);
}

TEST(MapEval, SameSeedSameResultsWhateverTheJobs) {
  const fs::path a = TempDir("a"), b = TempDir("b");
  MapEvalOptions o;
  o.seeds = 1;
  o.out_dir = a.string();
  StatusOr<MapEvalResult> ra = RunMapEval(ShortConfig(), o);
  o.out_dir = b.string();
  o.jobs = 2;
  StatusOr<MapEvalResult> rb = RunMapEval(ShortConfig(), o);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(ReadAll(a / "landing_points.csv"), ReadAll(b / "landing_points.csv"));
  ASSERT_EQ(ra->records.size(), rb->records.size());
  for (size_t i = 0; i < ra->records.size(); ++i) {
    EXPECT_EQ(ra->records[i].run_id, rb->records[i].run_id);
    EXPECT_EQ(ra->records[i].metrics.at("ape_rmse"), rb->records[i].metrics.at("ape_rmse"));
  }
  EXPECT_EQ(ra->table, rb->table);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(MapEval, BadLayerNamesTheKeyAndWritesNothing) {
  StatusOr<Config> c = LoadExperimentConfig("mapping_eval", {"map_eval.layers=[fisher, colour]"});
  ASSERT_TRUE(c.ok());
  const fs::path out = TempDir("bad");
  MapEvalOptions o;
  o.out_dir = out.string();
  StatusOr<MapEvalResult> r = RunMapEval(*c, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("map_eval.layers"), std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("colour"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vantage

#include "vantage/experiments/results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>
#include <vector>
#include <algorithm>

#include "vantage/experiments/sweep.h"
#include "vantage/experiments/table.h"

namespace vantage {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("vantage_runner_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunRecord Sample() {
  RunRecord r;
  r.run_id = "planner.name=iglov,seed=3~0000abcd";
  r.params = {{"planner.name", "iglov"}, {"note", "a \"quoted\", comma\nline"}};
  r.seed = 3;
  r.outcome = RunOutcome::kTrackingLost;
  r.message = "lost at frame 12";
  r.metrics = {{"ape_rmse", 0.1 + 0.2}, {"tiny", 1e-300}, {"nan", std::nan("")}};
  r.failure_time = 12.5;
  r.failure_x = -1.0 / 3.0;
  r.version = "0.1.0";
  r.git_sha = "abc";
  r.host = "h";
  r.config_hash = "0123456789abcdef";
  r.wall_time_seconds = 1.25;
  return r;
}

// The record's text (nlohmann-json): one line, keys in the record's order, integral values as
// integers (counts), non-finite ones as null, -0 kept as a double, strings escaped.
TEST(RunRecord, JsonTextIntegersNullsAndKeyOrder) {
  RunRecord r = Sample();
  r.metrics = {{"frames", 1500.0},    {"inf", std::numeric_limits<double>::infinity()},
               {"nan", std::nan("")}, {"neg", -3.0},
               {"neg_zero", -0.0},    {"x", 0.5}};
  const std::string j = RunRecordToJson(r);
  EXPECT_EQ(j.find('\n'), std::string::npos) << j;
  EXPECT_EQ(j.rfind("{\"run_id\":\"planner.name=iglov,seed=3~0000abcd\",\"params\":{", 0), 0u) << j;
  EXPECT_NE(j.find("\"metrics\":{\"frames\":1500,\"inf\":null,\"nan\":null,\"neg\":-3,"
                   "\"neg_zero\":-0.0,\"x\":0.5}"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"note\":\"a \\\"quoted\\\", comma\\nline\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"wall_time_seconds\":1.25}}"), std::string::npos) << j;
  StatusOr<RunRecord> back = RunRecordFromJson(j, "mem");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(std::signbit(back->metrics.at("neg_zero")));
}

TEST(RunRecord, JsonRoundTripIsBitExact) {
  const RunRecord r = Sample();
  StatusOr<RunRecord> back = RunRecordFromJson(RunRecordToJson(r), "mem");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->params, r.params);
  EXPECT_EQ(back->outcome, RunOutcome::kTrackingLost);
  EXPECT_EQ(back->metrics.at("ape_rmse"), r.metrics.at("ape_rmse"));  // bit-identical
  EXPECT_EQ(back->metrics.at("tiny"), 1e-300);
  EXPECT_TRUE(std::isnan(back->metrics.at("nan")));
  EXPECT_EQ(back->failure_x, r.failure_x);
  EXPECT_EQ(RunRecordToJson(*back), RunRecordToJson(r));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  RunRecord q = r;
  for (int i = 0; i < 200; ++i) q.metrics[std::to_string(i) + "m"] = u(rng) * std::pow(10.0, i % 40 - 20);
  StatusOr<RunRecord> qb = RunRecordFromJson(RunRecordToJson(q), "mem");
  ASSERT_TRUE(qb.ok());
  for (const auto& [k, v] : q.metrics) {
    if (std::isfinite(v)) {
      EXPECT_EQ(qb->metrics.at(k), v) << k;
    }
  }
}

TEST(RunRecord, MalformedJsonIsAParseErrorNamingTheSource) {
  StatusOr<RunRecord> r = RunRecordFromJson("{\"run_id\": \"x\"", "runs/x.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("runs/x.json"), std::string::npos);
  EXPECT_FALSE(RunRecordFromJson("{\"a\": 1}", "runs/y.json").ok());
}

TEST(RunRecord, WriteIsAtomicAndReadBackSorted) {
  const fs::path dir = TempDir("write");
  RunRecord a = Sample(), b = Sample();
  a.run_id = "b";
  b.run_id = "a";
  ASSERT_TRUE(WriteRunRecord(a, dir.string()).ok());
  ASSERT_TRUE(WriteRunRecord(b, dir.string()).ok());
  EXPECT_TRUE(RunRecordExists(dir.string(), "a"));
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  StatusOr<std::vector<RunRecord>> all = ReadRunRecords({dir.string()});
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].run_id, "a");
  fs::remove_all(dir);
}

// Every task of a Slurm array writes the sweep's config-<hash>.yaml: concurrent writers of one
// file must all succeed and leave one writer's whole text (a shared temporary name made one
// writer's rename fail with "cannot rename into place").
TEST(WriteFileAtomically, ConcurrentWritersOfOneFileAllSucceed) {
  const fs::path dir = TempDir("concurrent");
  const std::string path = (dir / "config.yaml").string();
  constexpr int kThreads = 8, kWrites = 200;
  std::vector<std::string> texts;
  for (int i = 0; i < kThreads; ++i) texts.push_back(std::string(4096, static_cast<char>('a' + i)));
  std::vector<int> failures(kThreads, 0);
  std::vector<std::thread> writers;
  for (int i = 0; i < kThreads; ++i) {
    writers.emplace_back([&, i] {
      for (int k = 0; k < kWrites; ++k) {
        if (!WriteFileAtomically(path, texts[static_cast<size_t>(i)]).ok()) ++failures[static_cast<size_t>(i)];
      }
    });
  }
  for (std::thread& w : writers) w.join();
  for (int i = 0; i < kThreads; ++i) EXPECT_EQ(failures[static_cast<size_t>(i)], 0) << "writer " << i;
  std::ifstream in(path, std::ios::binary);
  const std::string final_text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(std::find(texts.begin(), texts.end(), final_text), texts.end());
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

TEST(RunRecord, UnwritableFolderIsAnError) {
  const fs::path dir = TempDir("unwritable");
  std::ofstream(dir / "file") << "x";
  Status s = WriteRunRecord(Sample(), (dir / "file").string());  // a file, not a folder
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_FALSE(ReadRunRecords({(dir / "missing").string()}).ok());
  fs::remove_all(dir);
}

TEST(RunRecord, ConflictingShardsAreDetected) {
  const fs::path d1 = TempDir("c1"), d2 = TempDir("c2");
  RunRecord r = Sample();
  ASSERT_TRUE(WriteRunRecord(r, d1.string()).ok());
  r.wall_time_seconds = 99;  // timing differences are fine
  ASSERT_TRUE(WriteRunRecord(r, d2.string()).ok());
  EXPECT_TRUE(ReadRunRecords({d1.string(), d2.string()}).ok());
  r.metrics["ape_rmse"] = 5;
  ASSERT_TRUE(WriteRunRecord(r, d2.string()).ok());
  EXPECT_EQ(ReadRunRecords({d1.string(), d2.string()}).status().code(),
            StatusCode::kFailedPrecondition);
  fs::remove_all(d1);
  fs::remove_all(d2);
}

SweepGrid Grid() {
  SweepGrid g;
  g.axes["planner.name"] = {"rsdt", "iglov"};
  g.axes["polynomial.degree"] = {"4", "6", "8"};
  g.seeds = {0, 1};
  return g;
}

TEST(Sweep, GridIsCartesianInFixedOrderWithStableUniqueIds) {
  std::vector<RunSpec> runs = ExpandGrid(Grid());
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].params.at("planner.name"), "rsdt");
  EXPECT_EQ(runs[0].params.at("polynomial.degree"), "4");
  EXPECT_EQ(runs[0].seed, 0u);
  EXPECT_EQ(runs[1].seed, 1u);  // seed fastest
  EXPECT_EQ(runs[2].params.at("polynomial.degree"), "6");
  EXPECT_EQ(runs[6].params.at("planner.name"), "iglov");
  std::set<std::string> ids;
  for (const RunSpec& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
  EXPECT_EQ(ExpandGrid(Grid())[5].id, runs[5].id);
  // Values that sanitise alike still get distinct ids.
  EXPECT_NE(MakeRunId({{"s", "nlopt:LD_MMA"}}, 0), MakeRunId({{"s", "nlopt/LD_MMA"}}, 0));
}

TEST(Sweep, ShardsPartitionTheGrid) {
  std::vector<RunSpec> runs = ExpandGrid(Grid());
  int i = 0, n = 0;
  ASSERT_TRUE(ParseShard("1/3", &i, &n).ok());
  EXPECT_EQ(i, 1);
  EXPECT_EQ(n, 3);
  EXPECT_FALSE(ParseShard("3/3", &i, &n).ok());
  EXPECT_FALSE(ParseShard("a/3", &i, &n).ok());
  EXPECT_FALSE(ParseShard("1/3x", &i, &n).ok());
  std::multiset<std::string> all;
  for (int k = 0; k < 3; ++k) {
    for (const RunSpec& r : SelectShard(runs, k, 3)) all.insert(r.id);
  }
  EXPECT_EQ(all.size(), runs.size());
  for (const RunSpec& r : runs) EXPECT_EQ(all.count(r.id), 1u);
}

// A deterministic stand-in for a simulation run (the runner's own behaviour is under test).
RunRecord FakeRun(const RunSpec& s) {
  RunRecord r;
  r.run_id = s.id;
  r.params = s.params;
  r.seed = s.seed;
  std::mt19937_64 rng(s.seed * 1000 + std::stoul(s.params.at("polynomial.degree")));
  r.metrics["ape_rmse"] = std::uniform_real_distribution<double>(0, 1)(rng);
  r.outcome = s.params.at("planner.name") == "rsdt" && s.seed == 1 ? RunOutcome::kTrackingLost
                                                                   : RunOutcome::kOk;
  return r;
}

std::vector<std::string> Jsons(const std::string& dir) {
  std::vector<std::string> out;
  for (const RunRecord& r : *ReadRunRecords({dir})) out.push_back(RunRecordToJson(r));
  return out;
}

TEST(Sweep, ResultsDoNotDependOnJobsAndShardsMergeToTheWhole) {
  const std::vector<RunSpec> runs = ExpandGrid(Grid());
  const fs::path serial = TempDir("serial"), parallel = TempDir("parallel"),
                 s0 = TempDir("s0"), s1 = TempDir("s1");
  SweepOptions o;
  o.out_dir = serial.string();
  StatusOr<SweepProgress> p = RunSweep(runs, FakeRun, o);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->finished, 12);
  EXPECT_EQ(p->failed, 3);  // rsdt with seed 1, at each of the 3 degrees
  o.out_dir = parallel.string();
  o.jobs = 2;
  ASSERT_TRUE(RunSweep(runs, FakeRun, o).ok());
  EXPECT_EQ(Jsons(serial.string()), Jsons(parallel.string()));
  o.out_dir = s0.string();
  ASSERT_TRUE(RunSweep(SelectShard(runs, 0, 2), FakeRun, o).ok());
  o.out_dir = s1.string();
  ASSERT_TRUE(RunSweep(SelectShard(runs, 1, 2), FakeRun, o).ok());
  std::vector<std::string> merged;
  for (const RunRecord& r : *ReadRunRecords({s0.string(), s1.string()})) merged.push_back(RunRecordToJson(r));
  EXPECT_EQ(merged, Jsons(serial.string()));
  for (const auto& d : {serial, parallel, s0, s1}) fs::remove_all(d);
}

TEST(Sweep, RestartSkipsFinishedRuns) {
  const std::vector<RunSpec> runs = ExpandGrid(Grid());
  const fs::path dir = TempDir("resume");
  SweepOptions o;
  o.out_dir = dir.string();
  // "Killed" after a part: only the first shard ran.
  ASSERT_TRUE(RunSweep(SelectShard(runs, 0, 3), FakeRun, o).ok());
  int calls = 0;
  std::mutex m;
  RunFunction counting = [&](const RunSpec& s) {
    std::lock_guard<std::mutex> l(m);
    ++calls;
    return FakeRun(s);
  };
  StatusOr<SweepProgress> p = RunSweep(runs, counting, o);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->skipped, 4);
  EXPECT_EQ(calls, 8);
  EXPECT_EQ(ReadRunRecords({dir.string()})->size(), 12u);
  fs::remove_all(dir);
}

TEST(Sweep, SweepFileErrorsNameFileLineKey) {
  const fs::path dir = TempDir("sweepfile");
  const fs::path f = dir / "s.yaml";
  std::ofstream(f) << "sweep:\n  planner.name: [rsdt, iglov]\nseeds: 3\n";
  StatusOr<SweepGrid> g = ReadSweepFile(f.string());
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->seeds.size(), 3u);
  EXPECT_EQ(ExpandGrid(*g).size(), 6u);
  std::ofstream(f) << "sweep:\n  planner.name: [rsdt]\nseedz: 3\n";
  g = ReadSweepFile(f.string());
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("s.yaml:3: unknown key 'seedz'"), std::string::npos)
      << g.status().message();
  std::ofstream(f) << "sweep:\n  planner.name: []\n";
  EXPECT_FALSE(ReadSweepFile(f.string()).ok());
  EXPECT_EQ(ReadSweepFile((dir / "none.yaml").string()).status().code(), StatusCode::kIoError);
  fs::remove_all(dir);
}

TEST(Table, StudentTMatchesTables) {
  EXPECT_NEAR(StudentT975(1), 12.706, 1e-3);
  EXPECT_NEAR(StudentT975(10), 2.228, 1e-3);
  // The expansion used beyond the table, checked where the table is known (dof 30: 2.042,
  // dof 40: 2.021, dof 120: 1.980 from standard tables).
  EXPECT_NEAR(StudentT975(40), 2.021, 1.5e-3);
  EXPECT_NEAR(StudentT975(120), 1.980, 1e-3);
}

TEST(Table, CellsShowMeanCiAndFailures) {
  std::vector<RunRecord> recs;
  for (int i = 0; i < 4; ++i) {
    RunRecord r;
    r.run_id = "r" + std::to_string(i);
    r.params["planner.name"] = "iglov";
    r.outcome = i == 3 ? RunOutcome::kTrackingLost : RunOutcome::kOk;
    r.metrics["ape_rmse"] = 1.5 + i;  // 1.5, 2.5, 3.5 (and a lost 4.5)
    recs.push_back(r);
  }
  std::vector<const RunRecord*> ptrs;
  for (const RunRecord& r : recs) ptrs.push_back(&r);
  CellStats c = ComputeCellStats(ptrs, "ape_rmse");
  EXPECT_EQ(c.n, 3);
  EXPECT_EQ(c.failures, 1);
  EXPECT_DOUBLE_EQ(c.mean, 2.5);
  EXPECT_NEAR(c.ci95, 4.303 / std::sqrt(3.0), 1e-9);  // s = 1
  EXPECT_EQ(c.lost, 1);
  TableOptions t;
  t.group_by = {"planner.name"};
  t.metrics = {"ape_rmse"};
  const std::string md = RenderTable(recs, t);
  EXPECT_NE(md.find("| iglov | 3 / 4 (1 lost) | 2.500 ± 2.484 |"), std::string::npos) << md;
  t.format = TableFormat::kLatex;
  t.transpose = true;
  t.metric_labels = {"RMSE (m)"};
  const std::string tex = RenderTable(recs, t);
  EXPECT_NE(tex.find("RMSE (m) & 2.500 $\\pm$ 2.484 \\\\"), std::string::npos) << tex;
  t.format = TableFormat::kCsv;
  EXPECT_NE(RenderTable(recs, t).find(",iglov\n"), std::string::npos);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {
TEST(Table, GroupOrderPutsNamedGroupsFirst) {
  std::vector<RunRecord> recs(3);
  const char* names[] = {"iglov", "pas", "zeta"};
  for (int i = 0; i < 3; ++i) {
    recs[i].run_id = names[i];
    recs[i].params["planner.name"] = names[i];
    recs[i].outcome = RunOutcome::kOk;
    recs[i].metrics["m"] = i;
  }
  TableOptions t;
  t.group_by = {"planner.name"};
  t.metrics = {"m"};
  t.group_order = {"pas", "iglov"};
  const std::string md = RenderTable(recs, t);
  EXPECT_LT(md.find("| pas"), md.find("| iglov"));
  EXPECT_LT(md.find("| iglov"), md.find("| zeta"));
}
}  // namespace
}  // namespace vantage

// vantage run / vantage sweep — closed-loop experiments over planners, seeds and grids.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "commands.h"
#include "vantage/experiments/experiment.h"
#include "vantage/experiments/planner_factory.h"
#include "vantage/experiments/run_parameters.h"
#include "vantage/experiments/sim/world_config.h"
#include "vantage/experiments/table.h"

namespace vantage::cli {
namespace {

// "42 s", "3 min 5 s", "1 h 02 min".
std::string Duration(double seconds) {
  char buf[32];
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) {
    std::snprintf(buf, sizeof(buf), "%ld s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof(buf), "%ld min %ld s", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ld h %02ld min", s / 3600, (s / 60) % 60);
  }
  return buf;
}

// Progress of a batch of runs. On a terminal (stderr is a TTY) a line redrawn every second
// while runs are under way: runs done / total, camera frames simulated per second over all
// workers, ETA. Otherwise (logs) one such line after kFirstEstimateSeconds, then one line per
// finished run with the ETA. The ETA is the simulated time still to run divided by the
// simulated seconds per second seen so far, counting every unfinished run as lasting the whole
// path (ExpectedRunDuration(); unknown: the mean of the finished runs). Runs that lose tracking
// end early, so the batch usually finishes before the ETA; counting from the finished runs
// instead underestimates badly, since the early finishers are the runs that were lost early.
// Never touches a run's results.
class Progress {
 public:
  Progress(int total, double camera_rate, double run_duration)
      : total_(total), camera_rate_(camera_rate), run_duration_(run_duration),
        tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  ~Progress() { Stop(); }

  // Wall time after which a log gets its one line with the expected total duration.
  static constexpr double kFirstEstimateSeconds = 10.0;

  void Start() {
    ticker_ = std::thread([this] {
      std::unique_lock<std::mutex> lock(mutex_);
      bool estimated = false;
      while (!stop_) {
        if (wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) break;
        if (tty_) {
          std::fprintf(stderr, "\r%s ", LineLocked().c_str());
        } else if (!estimated && Elapsed() >= kFirstEstimateSeconds) {
          std::fprintf(stderr, "%s\n", LineLocked().c_str());
          estimated = true;
        }
      }
    });
  }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
      stop_ = true;
    }
    wake_.notify_all();
    if (ticker_.joinable()) ticker_.join();
    if (tty_) std::fprintf(stderr, "\r%s\n", LineLocked().c_str());
  }
  // A running run reached simulated time `t` (called from its worker thread).
  void Cycle(const std::string& run_id, double t) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[run_id] = t;
  }
  void Finished(const SweepProgress& p, const RunRecord& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(r.run_id);
    done_ = p.finished + p.skipped;
    failed_ = p.failed;
    auto d = r.metrics.find("duration_s");
    if (d != r.metrics.end() && std::isfinite(d->second)) {
      finished_sim_ += d->second;
      ++finished_with_duration_;
    }
    if (!tty_) {
      std::fprintf(stderr, "[%d/%d] %s: %s%s%s (%.1f s)%s\n", done_, total_, r.run_id.c_str(),
                   std::string(vantage::Name(r.outcome)).c_str(), r.message.empty() ? "" : " — ", r.message.c_str(),
                   r.wall_time_seconds, done_ < total_ ? (", ETA " + EtaLocked()).c_str() : "");
    }
  }

 private:
  double SimulatedLocked() const {
    double sim = finished_sim_;
    for (const auto& [id, t] : running_) sim += t;
    return sim;
  }
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::string EtaLocked() const {
    const double elapsed = Elapsed();
    const double sim = SimulatedLocked();
    const double per_run = run_duration_ > 0.0 ? run_duration_
                           : finished_with_duration_ > 0 ? finished_sim_ / finished_with_duration_
                                                         : 0.0;
    if (per_run <= 0.0 || sim <= 0.0 || elapsed <= 0.0) return "after the first run";
    const int waiting = std::max(0, total_ - done_ - static_cast<int>(running_.size()));
    double remaining = waiting * per_run;
    for (const auto& [id, t] : running_) remaining += std::max(0.0, per_run - t);
    return Duration(remaining / (sim / elapsed));
  }
  std::string LineLocked() const {
    const double elapsed = Elapsed();
    char buf[160];
    std::snprintf(buf, sizeof(buf), "[%d/%d runs, %d running, %d failed or lost] %.0f frames/s, %s, ETA %s",
                  done_, total_, static_cast<int>(running_.size()), failed_,
                  elapsed > 0 ? SimulatedLocked() * camera_rate_ / elapsed : 0.0,
                  Duration(elapsed).c_str(), done_ == total_ ? "0 s" : EtaLocked().c_str());
    return buf;
  }

  const int total_;
  const double camera_rate_;  // camera frames per simulated second
  const double run_duration_;  // expected simulated time per run [s], 0 = unknown
  const bool tty_;
  const std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread ticker_;
  bool stop_ = false;
  std::map<std::string, double> running_;  // run id -> simulated time reached
  int done_ = 0, failed_ = 0, finished_with_duration_ = 0;
  double finished_sim_ = 0.0;
};

// Simulated seconds one run of `config` lasts: the path (world trajectory at
// experiment.offset) at robot.speed, capped by experiment.max_time; 0 when it cannot be read
// (the ETA then waits for the first finished run).
double ExpectedRunDuration(const Config& config) {
  StatusOr<std::string> scenario = config.GetString("experiment.scenario");
  StatusOr<double> offset = config.GetDouble("experiment.offset", -1e6, 1e6);
  StatusOr<double> speed = config.GetDouble("robot.speed", 0.0, 1e6);
  StatusOr<double> max_time = config.GetDouble("experiment.max_time", 0.0, 1e12);
  if (!scenario.ok() || !offset.ok() || !speed.ok() || !max_time.ok() || *speed <= 0.0) return 0.0;
  StatusOr<std::pair<std::string, std::string>> text = ResolveConfigText("worlds/" + *scenario + ".yaml");
  if (!text.ok()) text = ResolveConfigText(*scenario);
  if (!text.ok()) return 0.0;
  StatusOr<sim::WorldConfig> world = sim::LoadWorldConfigFromString(text->first, text->second);
  if (!world.ok()) return 0.0;
  StatusOr<sim::Polyline> path = world->TrajectoryWithOffset(*offset);
  if (!path.ok()) return 0.0;
  const double whole = path->Length() / *speed;
  return *max_time > 0.0 ? std::min(*max_time, whole) : whole;
}

// Config::Set's messages start with "--set"; for a sweep file's set:/sweep: entries the file
// and line are given instead.
std::string WithoutSetPrefix(const std::string& message) {
  const std::string prefix = "--set: ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

// Checks that the output folder can be written before any run starts.
// Checks that the output folder can be written before any run starts (the probe file is
// removed again). An empty --out would write into the current directory: an error.
Status PrepareOutDir(const std::string& dir) {
  if (dir.empty()) return Status::InvalidArgument("--out must name a folder (got '')");
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(dir) / "runs", ec);
  if (ec) return Status::IoError(dir + ": cannot create output folder: " + ec.message());
  const std::string probe = (std::filesystem::path(dir) / ".write_test").string();
  VANTAGE_RETURN_IF_ERROR(WriteFileAtomically(probe, "ok\n"));
  std::filesystem::remove(probe, ec);
  return Status::Ok();
}

// Checks every run's configuration before anything runs or is written, and gives each run its
// id. The content of the files a run reads (its world) is part of its id, so that an edited
// world is rerun. False (after a message) for a bad run or two runs with one id.
bool AssignRunIds(const Config& base, const std::string& hash, std::vector<RunSpec>* runs) {
  for (RunSpec& r : *runs) {
    Config c = base;
    Status st;
    for (const auto& [key, value] : r.params) {
      if (st.ok()) st = c.Set(key + "=" + value);
    }
    if (st.ok()) st = ValidateExperimentConfig(c);
    StatusOr<std::string> inputs = st.ok() ? RunInputsHash(c) : StatusOr<std::string>(st);
    if (!inputs.ok()) {
      r.params[kConfigHashParam] = hash;
      std::cerr << "vantage: run " << MakeRunId(r.params, r.seed) << ": "
                << inputs.status().message() << "\n";
      return false;
    }
    r.params[kConfigHashParam] = hash;
    r.params[kInputsHashParam] = *inputs;
    r.id = MakeRunId(r.params, r.seed);
  }
  // Two runs with one id would run twice and race for one record file.
  std::set<std::string> ids;
  for (const RunSpec& r : *runs) {
    if (!ids.insert(r.id).second) {
      std::cerr << "vantage: run " << r.id
                << " appears twice (a planner or seed listed twice?)\n";
      return false;
    }
  }
  return true;
}

// The APE table of this configuration's records in `out` (the main command's output); 1 on a
// read error.
int PrintRunTable(const std::string& out, const std::string& hash,
                  const std::vector<std::string>& planner_order) {
  StatusOr<std::vector<RunRecord>> records = ReadRunRecords({out});
  if (!records.ok()) {
    std::cerr << "vantage: " << records.status().message() << "\n";
    return 1;
  }
  std::vector<RunRecord> mine;
  for (RunRecord& r : *records) {
    if (r.params.count(kConfigHashParam) && r.params.at(kConfigHashParam) == hash) mine.push_back(std::move(r));
  }
  TableOptions t;
  t.group_by = {"planner.name"};
  t.metrics = {"ape_mean", "ape_rmse"};
  t.metric_labels = {"APE mean (m)", "APE RMSE (m)"};
  t.transpose = true;
  t.group_order = planner_order;
  StatusOr<std::map<std::string, std::string>> defaults = DefaultParameterValues();
  if (!defaults.ok()) {
    std::cerr << "vantage: " << defaults.status().message() << "\n";
    return 1;
  }
  t.defaults = *defaults;
  // What the table shows (scenario, offset, the run parameters of this configuration).
  std::cout << FormatTableDescription(DescribeTable(mine, t), t.format) << RenderTable(mine, t);
  for (const RunRecord& r : mine) {
    if (r.outcome == RunOutcome::kError) {
      std::cerr << "error in " << r.run_id << ": " << r.message << "\n";
    }
  }
  return 0;
}

int Execute(const Config& base, std::vector<RunSpec> runs, int jobs, const std::string& out,
            bool print_table, const std::vector<std::string>& planner_order = {}) {
  // The base config's hash is part of every run id: changing the config never reuses
  // records of another config from the same folder.
  const std::string hash = base.Hash();
  if (out.empty()) {
    std::cerr << "vantage: --out must name a folder (got '')\n";
    return 2;
  }
  if (!AssignRunIds(base, hash, &runs)) return 2;
  if (Status st = PrepareOutDir(out); !st.ok()) {
    std::cerr << "vantage: " << st.message() << "\n";
    return 1;
  }
  if (Status st = WriteFileAtomically((std::filesystem::path(out) / ("config-" + hash + ".yaml")).string(),
                                      base.ToYaml());
      !st.ok()) {
    std::cerr << "vantage: " << st.message() << "\n";
    return 1;
  }
  // The progress line's frame rate and first ETA (before a run has finished).
  StatusOr<double> camera_rate = base.GetDouble("camera.rate", 0.0, 1e6);
  const double run_duration = ExpectedRunDuration(base);
  Progress progress(static_cast<int>(runs.size()), camera_rate.ok() ? *camera_rate : 0.0, run_duration);
  SweepOptions options;
  options.jobs = jobs;
  options.out_dir = out;
  options.on_run_finished = [&](const SweepProgress& p, const RunRecord& r) { progress.Finished(p, r); };
  const std::string artifacts = (std::filesystem::path(out) / "artifacts").string();
  std::cerr << runs.size() << " runs on " << jobs << (jobs == 1 ? " job" : " jobs");
  if (run_duration > 0.0) std::cerr << ", about " << Duration(run_duration) << " of simulated time each";
  std::cerr << "; the expected total follows after " << Duration(Progress::kFirstEstimateSeconds) << "\n";
  progress.Start();
  StatusOr<SweepProgress> result = RunSweep(
      runs,
      [&base, &artifacts, &progress](const RunSpec& s) {
        ClosedLoopObserver observer;
        observer.on_planning_cycle = [&progress, &s](const ClosedLoopView& v) {
          progress.Cycle(s.id, v.time);
          return Status::Ok();
        };
        return RunExperiment(base, s, artifacts, observer);
      },
      options);
  progress.Stop();
  if (!result.ok()) {
    std::cerr << "vantage: " << result.status().message() << "\n";
    return 1;
  }
  std::cerr << result->finished << " runs finished (" << result->failed << " failed or lost), "
            << result->skipped << " already done";
  if (result->elsewhere > 0) {
    std::cerr << " (" << result->elsewhere << " of them by a concurrent sweep on this folder)";
  }
  std::cerr << "; results in " << out << "\n";
  if (result->unclaimed > 0) {
    std::cerr << "vantage: warning: " << out << " has no file locks (flock): " << result->unclaimed
              << " runs ran without a claim, a concurrent sweep may have computed them too\n";
  }
  if (print_table) return PrintRunTable(out, hash, planner_order);
  return 0;
}

}  // namespace

// NOLINTNEXTLINE(readability-function-size): CLI11 declarations, one per flag of `vantage run`
void RegisterRunCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string config;
    std::vector<std::string> planners;
    int seeds = 0;
    int jobs = 1;
    std::string out = "results/run";
    std::vector<std::string> overrides;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Closed-loop runs of one scenario x planners x seeds; prints the APE table. With no "
             "CONFIG: the embedded default (Sim2, all five planners).");
  cmd->add_option("config", args->config, "config file or embedded name (sim1, sim2, mapping_eval)");
  // The defaults of --planners and --seeds are config keys: shown as the embedded defaults.
  std::string default_planners = "?", default_seeds = "?";
  if (StatusOr<Config> d = LoadExperimentConfig("", {}); d.ok()) {
    if (const Config::Entry* e = d->Find("experiment.planners")) default_planners = e->text;
    if (const Config::Entry* e = d->Find("experiment.seeds")) default_seeds = e->text;
  }
  cmd->add_option("--planners", args->planners,
                  "planners, comma-separated (default: experiment.planners, " + default_planners + ")")
      ->delimiter(',');
  cmd->add_option("--seeds", args->seeds,
                  "seeds per planner, 0..N-1 (default: experiment.seeds, " + default_seeds + ")")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs", args->jobs, "parallel runs")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--set", args->overrides, "override a config key: key.path=value (repeatable)");
  cmd->callback([args, &exit_code] {
    StatusOr<Config> config = LoadExperimentConfig(args->config, args->overrides);
    if (!config.ok()) {
      std::cerr << "vantage run: " << config.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    std::vector<std::string> planners = args->planners;
    if (planners.empty()) {
      StatusOr<std::vector<std::string>> p = config->GetStringList("experiment.planners");
      if (!p.ok()) {
        std::cerr << "vantage run: " << p.status().message() << "\n";
        exit_code.value = 2;
        return;
      }
      planners = *p;
    }
    // planner.name is the grid axis of `vantage run`: a --set of it would be silently replaced
    // by every planner of the list (issue 16 item 7).
    for (const std::string& o : args->overrides) {
      if (o.rfind("planner.name=", 0) == 0) {
        std::cerr << "vantage run: --set " << o
                  << ": vantage run takes the planners from --planners (or experiment.planners)\n";
        exit_code.value = 2;
        return;
      }
    }
    if (planners.empty()) {
      std::cerr << "vantage run: no planners to run (--planners or experiment.planners is empty)\n";
      exit_code.value = 2;
      return;
    }
    const std::vector<std::string> known = PlannerNames();
    for (const std::string& p : planners) {
      if (std::find(known.begin(), known.end(), p) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        std::cerr << "vantage run: unknown planner '" << p << "' (valid: " << list << ")\n";
        exit_code.value = 2;
        return;
      }
    }
    int seeds = args->seeds;
    if (seeds == 0) {
      StatusOr<std::int64_t> s = config->GetInt("experiment.seeds", 1, 100000);
      if (!s.ok()) {
        std::cerr << "vantage run: " << s.status().message() << "\n";
        exit_code.value = 2;
        return;
      }
      seeds = static_cast<int>(*s);
    }
    SweepGrid grid;
    grid.axes["planner.name"] = planners;
    grid.seeds.clear();
    for (int s = 0; s < seeds; ++s) grid.seeds.push_back(static_cast<std::uint64_t>(s));
    exit_code.value = Execute(*config, ExpandGrid(grid), args->jobs, args->out, true, planners);
  });
}

void RegisterSweepCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string sweep;
    int jobs = 1;
    std::string shard = "0/1";
    std::string out = "results/sweep";
    std::vector<std::string> overrides;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("sweep", "The cartesian grid of a sweep file (resumable, shardable)");
  cmd->add_option("sweep", args->sweep, "sweep file (base, set, sweep, seeds)")->required();
  cmd->add_option("--jobs", args->jobs, "parallel runs")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--shard", args->shard, "run only shard I of N (I/N, 0-based)")->capture_default_str();
  cmd->add_option("--out", args->out,
                  "output folder (shared by all shards; concurrent sweeps on it share the work)")
      ->capture_default_str();
  cmd->add_option("--set", args->overrides, "override a config key: key.path=value (repeatable)");
  cmd->callback([args, &exit_code] {
    StatusOr<SweepGrid> grid = ReadSweepFile(args->sweep);
    if (!grid.ok()) {
      std::cerr << "vantage sweep: " << grid.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    int index = 0, count = 1;
    if (Status st = ParseShard(args->shard, &index, &count); !st.ok()) {
      std::cerr << "vantage sweep: " << st.message() << "\n";
      exit_code.value = 2;
      return;
    }
    // Paths in the sweep file resolve against its directory: base:, and the world named in
    // set: or on a sweep axis (docs/configs.md, "Paths").
    for (auto& [assignment, where] : grid->set) {
      const std::string prefix = std::string(kWorldKey) + "=";
      if (assignment.rfind(prefix, 0) == 0) {
        assignment = prefix + ResolveWorldReference(assignment.substr(prefix.size()), args->sweep);
      }
    }
    if (auto axis = grid->axes.find(kWorldKey); axis != grid->axes.end()) {
      for (std::string& value : axis->second) value = ResolveWorldReference(value, args->sweep);
    }
    // base:, then the sweep file's set: (errors name the sweep file and line), then --set.
    StatusOr<Config> config = LoadExperimentConfig(grid->base, {}, args->sweep);
    if (!config.ok()) {
      std::cerr << "vantage sweep: " << config.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    for (const auto& [assignment, where] : grid->set) {
      if (Status st = config->Set(assignment); !st.ok()) {
        std::cerr << "vantage sweep: " << where << ": key 'set': " << WithoutSetPrefix(st.message())
                  << "\n";
        exit_code.value = 2;
        return;
      }
    }
    for (const std::string& o : args->overrides) {
      if (Status st = config->Set(o); !st.ok()) {
        std::cerr << "vantage sweep: " << st.message() << "\n";
        exit_code.value = 2;
        return;
      }
    }
    // Every value of every sweep axis, checked against the config with the sweep file's
    // line (not reported later as a --set error of one run, issue 16 item 9).
    for (const auto& [key, values] : grid->axes) {
      for (const std::string& value : values) {
        Config probe = *config;
        if (Status st = probe.Set(key + "=" + value); !st.ok()) {
          std::cerr << "vantage sweep: " << grid->axis_lines[key] << ": key 'sweep." << key
                    << "': " << WithoutSetPrefix(st.message()) << "\n";
          exit_code.value = 2;
          return;
        }
      }
    }
    std::vector<RunSpec> runs = SelectShard(ExpandGrid(*grid), index, count);
    exit_code.value = Execute(*config, runs, args->jobs, args->out, false);
  });
}

}  // namespace vantage::cli

#include "vantage/experiments/sweep.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <new>
#include <thread>

#include "vantage/experiments/yaml_load.h"

namespace vantage {
namespace {

std::string Line(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

// Largest sensible seed count for one sweep file; guards against typos like `seeds: 1e9`.
constexpr std::int64_t kMaxSeeds = 100000;

// Readable part of a run id at most; with "~" and 16 hex digits an id stays below 180 bytes.
constexpr std::size_t kMaxReadableIdBytes = 160;

// A run's claim: `<out>/runs/<id>.claim`, flock()ed exclusively while the run computes and its
// record is written, so concurrent sweeps on one folder never compute a run twice. The kernel
// drops the lock when the process dies (however it dies), so a claim never goes stale: a left-
// over file without a lock is simply taken over. The file holds "pid host" for diagnostics.
//
// The holder removes the file when done (while still holding the lock). Whoever locked the
// removed file meanwhile notices that the path no longer names the locked file and retries, so
// a lock is only ever held on the file the path names, and only the holder removes it.
class RunClaim {
 public:
  enum class State { kClaimed, kHeldElsewhere, kNoLocking };

  RunClaim() = default;
  RunClaim(const RunClaim&) = delete;
  RunClaim& operator=(const RunClaim&) = delete;
  ~RunClaim() {
    if (fd_ < 0) return;
    ::unlink(path_.c_str());  // before close: nobody else holds a lock on this file now
    ::close(fd_);
  }

  // Non-blocking (`wait` false): kHeldElsewhere when another process holds the claim.
  // Blocking: waits until the holder finishes or dies. kNoLocking when the file system has no
  // locks (the run then goes ahead unclaimed, as before claims existed).
  Status Acquire(const std::string& out_dir, const std::string& id, bool wait) {
    path_ = (std::filesystem::path(out_dir) / "runs" / (id + ".claim")).string();
    while (true) {
      const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0) {
        return Status::IoError(path_ + ": cannot create claim file: " + std::strerror(errno));
      }
      int rc = 0;
      do {
        rc = ::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB));
      } while (rc != 0 && errno == EINTR);
      if (rc != 0) {
        const int error = errno;
        if (error == ENOLCK || error == EOPNOTSUPP || error == ENOSYS || error == EINVAL) {
          fd_ = fd;  // removed again when the run is done
          state_ = State::kNoLocking;
          return Status::Ok();
        }
        ::close(fd);
        if (error == EWOULDBLOCK) {
          state_ = State::kHeldElsewhere;
          return Status::Ok();
        }
        return Status::IoError(path_ + ": cannot lock claim file: " + std::strerror(error));
      }
      struct stat locked {}, named {};
      if (::fstat(fd, &locked) == 0 && ::stat(path_.c_str(), &named) == 0 &&
          locked.st_dev == named.st_dev && locked.st_ino == named.st_ino) {
        fd_ = fd;
        break;
      }
      ::close(fd);  // its previous holder removed it after we opened it: claim the new one
    }
    state_ = State::kClaimed;
    std::array<char, 256> host{};
    if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
    const std::string owner = std::to_string(::getpid()) + " " + host.data() + "\n";
    const bool noted = ::ftruncate(fd_, 0) == 0 &&
                       ::write(fd_, owner.data(), owner.size()) == static_cast<ssize_t>(owner.size());
    static_cast<void>(noted);  // diagnostics only: the lock is valid without the note
    return Status::Ok();
  }
  State state() const { return state_; }

 private:
  std::string path_;
  int fd_ = -1;  // open while claimed (or unlockable), -1 otherwise
  State state_ = State::kHeldElsewhere;
};

// `sweep:` — key: [values] (or one scalar value) per axis.
Status ReadSweepAxes(const std::string& path, const YAML::Node& v, SweepGrid* grid) {
  if (!v.IsMap())
    return Status::ParseError(Line(path, v) + ": key 'sweep': expected a map of key: [values]");
  for (const auto& axis : v) {
    const std::string name = axis.first.as<std::string>();
    std::vector<std::string> values;
    if (axis.second.IsSequence()) {
      for (const auto& item : axis.second) {
        if (!item.IsScalar()) {
          return Status::ParseError(Line(path, item) + ": key 'sweep." + name +
                                    "': values must be scalars");
        }
        if (std::find(values.begin(), values.end(), item.Scalar()) != values.end()) {
          return Status::InvalidArgument(Line(path, item) + ": key 'sweep." + name + "': value '" +
                                         item.Scalar() +
                                         "' is listed twice (the runs would repeat)");
        }
        values.push_back(item.Scalar());
      }
    } else if (axis.second.IsScalar()) {
      values.push_back(axis.second.Scalar());
    }
    if (values.empty()) {
      return Status::ParseError(Line(path, axis.second) + ": key 'sweep." + name + "': no values");
    }
    grid->axes[name] = values;
    grid->axis_lines[name] = Line(path, axis.first);
  }
  return Status::Ok();
}

// `seeds:` — a count N (seeds 0..N-1) or a list of distinct seeds.
Status ReadSweepSeeds(const std::string& path, const YAML::Node& v, SweepGrid* grid) {
  grid->seeds.clear();
  if (v.IsSequence()) {
    for (const auto& s : v) {
      const std::uint64_t seed = s.as<std::uint64_t>();
      if (std::find(grid->seeds.begin(), grid->seeds.end(), seed) != grid->seeds.end()) {
        return Status::InvalidArgument(Line(path, s) + ": key 'seeds': seed " +
                                       std::to_string(seed) +
                                       " is listed twice (the runs would repeat)");
      }
      grid->seeds.push_back(seed);
    }
  } else {
    const std::int64_t n = v.as<std::int64_t>();
    if (n < 1 || n > kMaxSeeds) {
      return Status::InvalidArgument(Line(path, v) + ": key 'seeds': " + v.Scalar() +
                                     " is out of range [1, " + std::to_string(kMaxSeeds) + "]");
    }
    for (std::int64_t s = 0; s < n; ++s) grid->seeds.push_back(static_cast<std::uint64_t>(s));
  }
  if (grid->seeds.empty()) return Status::InvalidArgument(Line(path, v) + ": key 'seeds': empty");
  return Status::Ok();
}

// `set:` — key: value (a scalar or a sequence of scalars) overrides of every run.
Status ReadSweepSet(const std::string& path, const YAML::Node& v, SweepGrid* grid) {
  if (!v.IsMap()) {
    return Status::ParseError(Line(path, v) + ": key 'set': expected a map of key: value");
  }
  for (const auto& entry : v) {
    const std::string name = entry.first.as<std::string>();
    std::string value;
    if (entry.second.IsScalar()) {
      value = entry.second.Scalar();
    } else if (entry.second.IsSequence()) {
      value = "[";
      for (const auto& item : entry.second) {
        if (!item.IsScalar()) {
          return Status::ParseError(Line(path, item) + ": key 'set." + name +
                                    "': sequence items must be scalars");
        }
        value += (value.size() > 1 ? ", " : "") + item.Scalar();
      }
      value += "]";
    } else {
      return Status::ParseError(Line(path, entry.second) + ": key 'set." + name +
                                "': expected a scalar or a sequence");
    }
    grid->set.emplace_back(name + "=" + value, Line(path, entry.first));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<SweepGrid> ReadSweepFile(const std::string& path) {
  StatusOr<YAML::Node> loaded = LoadYamlFile(path);  // also rejects repeated keys
  if (!loaded.ok()) {
    if (loaded.status().code() == StatusCode::kIoError) {
      return Status::IoError(path + ": cannot open sweep file");
    }
    return loaded.status();
  }
  const YAML::Node root = *loaded;
  if (!root.IsMap()) {
    return Status::ParseError(path + ": a sweep file is a map (base, set, sweep, seeds)");
  }
  SweepGrid grid;
  try {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      if (key == "base") {
        if (!v.IsScalar()) return Status::ParseError(Line(path, v) + ": key 'base': expected a file path");
        grid.base = v.Scalar();
      } else if (key == "sweep") {
        VANTAGE_RETURN_IF_ERROR(ReadSweepAxes(path, v, &grid));
      } else if (key == "seeds") {
        VANTAGE_RETURN_IF_ERROR(ReadSweepSeeds(path, v, &grid));
      } else if (key == "set") {
        VANTAGE_RETURN_IF_ERROR(ReadSweepSet(path, v, &grid));
      } else {
        return Status::InvalidArgument(Line(path, kv.first) + ": unknown key '" + key +
                                       "' (expected base, set, sweep, seeds)");
      }
    }
  } catch (const YAML::Exception& ex) {
    return Status::ParseError(path + ":" + std::to_string(ex.mark.line + 1) + ": " + ex.msg);
  }
  return grid;
}

std::string MakeRunId(const std::map<std::string, std::string>& params, std::uint64_t seed) {
  std::string exact;
  for (const auto& [k, v] : params) exact += k + "=" + v + ",";
  exact += "seed=" + std::to_string(seed);
  std::string safe;
  for (char c : exact) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '=' || c == ',' || c == '-';
    safe += ok ? c : '_';
  }
  // The readable part may collide after sanitising; a hash of the exact text keeps ids unique.
  std::uint32_t h = 2166136261u;  // FNV-1a 32
  for (unsigned char c : exact) {
    h ^= c;
    h *= 16777619u;
  }
  // Long ids (many or long parameters) would exceed the 255-byte file-name limit of
  // `runs/<id>.json.tmp`: the readable part is cut and a 64-bit hash of the exact text keeps
  // them unique. Short ids keep their historical form (existing results stay valid).
  if (safe.size() > kMaxReadableIdBytes) {
    std::uint64_t h64 = 14695981039346656037ull;  // FNV-1a 64
    for (unsigned char c : exact) {
      h64 ^= c;
      h64 *= 1099511628211ull;
    }
    char buf64[20];
    std::snprintf(buf64, sizeof(buf64), "%016llx", static_cast<unsigned long long>(h64));
    return safe.substr(0, kMaxReadableIdBytes) + "~" + buf64;
  }
  char buf[10];
  std::snprintf(buf, sizeof(buf), "%08x", h);
  return safe + "~" + buf;
}

std::vector<RunSpec> ExpandGrid(const SweepGrid& grid) {
  std::vector<std::map<std::string, std::string>> points = {{}};
  for (const auto& [key, values] : grid.axes) {  // std::map: keys sorted
    std::vector<std::map<std::string, std::string>> next;
    for (const auto& p : points) {
      for (const std::string& v : values) {
        auto q = p;
        q[key] = v;
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  std::vector<RunSpec> runs;
  for (const auto& p : points) {
    for (std::uint64_t seed : grid.seeds) {
      runs.push_back(RunSpec{MakeRunId(p, seed), p, seed});
    }
  }
  return runs;
}

Status ParseShard(const std::string& text, int* index, int* count) {
  int i = -1, n = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n) {
    return Status::InvalidArgument("--shard '" + text + "': expected I/N with 0 <= I < N");
  }
  *index = i;
  *count = n;
  return Status::Ok();
}

std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, int index, int count) {
  std::vector<RunSpec> out;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(count)) == index) out.push_back(runs[i]);
  }
  return out;
}

namespace {

// The runs without a record in out_dir (the others are counted as skipped).
std::vector<const RunSpec*> RunsWithoutRecord(const std::vector<RunSpec>& runs,
                                              const std::string& out_dir, SweepProgress* progress) {
  std::vector<const RunSpec*> todo;
  for (const RunSpec& s : runs) {
    if (RunRecordExists(out_dir, s.id)) {
      ++progress->skipped;
    } else {
      todo.push_back(&s);
    }
  }
  return todo;
}

// Runs spec into *record; an exception it throws is returned as a message (empty: none).
std::string RunCatching(const RunFunction& run, const RunSpec& spec, RunRecord* record) {
  try {
    *record = run(spec);
  } catch (const std::bad_alloc&) {
    return "out of memory during the run";
  } catch (const std::exception& e) {
    return std::string("exception during the run: ") + e.what();
  } catch (...) {
    return "exception of unknown type during the run";
  }
  return "";
}

// Calls task(i) for i in [0, count) on up to `jobs` threads (the caller's among them), each i
// once, in order of claim; once a task returns false no further task starts.
void ForEachInPool(int jobs, size_t count, const std::function<bool(size_t)>& task) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    while (true) {
      const size_t i = next.fetch_add(1);
      if (i >= count) return;
      if (!task(i)) {
        next = count;  // stop handing out work
        return;
      }
    }
  };
  const int threads = std::min<int>(jobs, static_cast<int>(std::max<size_t>(count, 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace

StatusOr<SweepProgress> RunSweep(const std::vector<RunSpec>& runs, const RunFunction& run,
                                 const SweepOptions& options) {
  if (options.jobs < 1) return Status::InvalidArgument("--jobs must be >= 1");
  if (options.out_dir.empty()) return Status::InvalidArgument("no output folder given");
  SweepProgress progress;
  progress.total = static_cast<int>(runs.size());
  const std::vector<const RunSpec*> todo = RunsWithoutRecord(runs, options.out_dir, &progress);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(options.out_dir) / "runs", ec);
  if (ec) {
    return Status::IoError(options.out_dir + ": cannot create output folder: " + ec.message());
  }
  std::mutex mutex;
  Status first_error;
  // Runs another process held a claim on in the first pass; the second pass waits for them.
  std::vector<const RunSpec*> deferred;
  auto fail = [&](Status st) {  // with `mutex` held
    if (first_error.ok()) first_error = std::move(st);
  };
  // Claims, computes and records one run; false stops this sweep (first_error is set).
  auto process = [&](const RunSpec& spec, bool wait) -> bool {
    RunClaim claim;
    if (Status st = claim.Acquire(options.out_dir, spec.id, wait); !st.ok()) {
      std::lock_guard<std::mutex> lock(mutex);
      fail(st);
      return false;
    }
    if (claim.state() == RunClaim::State::kHeldElsewhere) {
      std::lock_guard<std::mutex> lock(mutex);
      deferred.push_back(&spec);
      return true;
    }
    if (claim.state() == RunClaim::State::kNoLocking) {
      std::lock_guard<std::mutex> lock(mutex);
      ++progress.unclaimed;
    }
    // Another sweep may have finished it between our listing and our claim.
    if (RunRecordExists(options.out_dir, spec.id)) {
      std::lock_guard<std::mutex> lock(mutex);
      ++progress.skipped;
      ++progress.elsewhere;
      return true;
    }
    // An exception must not escape a worker thread (std::terminate, exit 134). It is not a
    // result either (out of memory says nothing about the planner): no record is written,
    // so a rerun retries the run, and the sweep stops handing out work and fails.
    RunRecord record;
    if (const std::string exception = RunCatching(run, spec, &record); !exception.empty()) {
      std::lock_guard<std::mutex> lock(mutex);
      fail(Status::Internal("run " + spec.id + ": " + exception +
                            " (no record written; rerun to retry it)"));
      return false;
    }
    const Status written = WriteRunRecord(record, options.out_dir);
    std::lock_guard<std::mutex> lock(mutex);
    if (!written.ok()) {
      fail(written);  // the results folder is unusable
      return false;
    }
    ++progress.finished;
    if (record.outcome != RunOutcome::kOk) ++progress.failed;
    if (options.on_run_finished) options.on_run_finished(progress, record);
    return true;
  };
  // Pass 1 claims without waiting; pass 2 waits for the claims other sweeps held (a run whose
  // holder died is then computed here), so a sweep returns only when every run has a record.
  for (const bool wait : {false, true}) {
    const std::vector<const RunSpec*> pass = wait ? deferred : todo;
    deferred.clear();
    ForEachInPool(options.jobs, pass.size(), [&](size_t i) { return process(*pass[i], wait); });
    if (!first_error.ok()) return first_error;
  }
  return progress;
}

}  // namespace vantage

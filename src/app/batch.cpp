#include "app/batch.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "app/files.h"
#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::app {

namespace {

using Clock = std::chrono::steady_clock;

// The build of trigrasp that runs: the hash of this executable.
const std::string& CodeHash() {
  static const std::string hash = FileHash("/proc/self/exe");
  return hash;
}

nlohmann::json Provenance(const EpisodeBatch& batch) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const std::string& path : batch.inputs) inputs[path] = FileHash(path);
  return {{"code", CodeHash()}, {"inputs", inputs}};
}

// What identifies the run a record comes from: all that determines it but the seed.
nlohmann::json Identity(const nlohmann::json& record) {
  nlohmann::json settings = record.value("settings", nlohmann::json::object());
  if (settings.is_object()) settings.erase("threads");
  return {{"planner", record.value("planner", nlohmann::json())},
          {"settings", settings},
          {"provenance", record.value("provenance", nlohmann::json())}};
}

std::string Shown(const nlohmann::json& value) { return value.is_null() ? "none" : value.dump(); }

// The differences between this run's identity and a record's, in words.
std::string Difference(const nlohmann::json& here, const nlohmann::json& there) {
  if (here["planner"] != there["planner"])
    return "the planner is " + Shown(here["planner"]) + " here and " + Shown(there["planner"]) +
           " in the file";
  std::vector<std::string> keys;
  for (const auto* settings : {&here["settings"], &there["settings"]})
    if (settings->is_object())
      for (const auto& [key, value] : settings->items()) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::string settings;
  for (const std::string& key : keys) {
    const nlohmann::json a = here["settings"].value(key, nlohmann::json());
    const nlohmann::json b = there["settings"].value(key, nlohmann::json());
    if (a == b) continue;
    settings += (settings.empty() ? "" : ", ") + key + " (" + Shown(a) + " here, " + Shown(b) +
                " in the file)";
  }
  if (!settings.empty()) return "the settings differ: " + settings;
  const nlohmann::json& p = here["provenance"];
  const nlohmann::json& q = there["provenance"];
  if (!q.is_object()) return "the file's records do not say which inputs and build made them";
  if (p.value("inputs", nlohmann::json()) != q.value("inputs", nlohmann::json())) {
    const nlohmann::json a = p.value("inputs", nlohmann::json::object());
    const nlohmann::json b = q.value("inputs", nlohmann::json::object());
    for (const auto& [path, hash] : a.items())
      if (b.value(path, nlohmann::json()) != hash)
        return b.contains(path) ? "the input " + path + " has other content than in the file's run"
                                : "the input " + path + " is not the file's run's";
    return "the file's run read other inputs";
  }
  return "the file's records come from another build of trigrasp";
}

// What `path` holds, by seed: every line a record with a seed, but a torn last line (of an
// interrupted run), which is dropped. A file with any other line is not a results file and is
// refused rather than overwritten.
std::map<std::uint64_t, std::string> ReadFinished(const std::string& path) {
  std::map<std::uint64_t, std::string> done;
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  long number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    const bool last = end == std::string::npos;
    if (last) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("seed") && j["seed"].is_number_unsigned()) {
      done[j["seed"].get<std::uint64_t>()] = line;
    } else if (!(last && line[0] == '{')) {  // a record cut short by an interrupted run is dropped
      throw InputError(path + ": is not a trigrasp results file (line " + std::to_string(number) +
                       " is not an episode record); refusing to overwrite it (use another --out)");
    }
  }
  return done;
}

// An exclusive lock on PATH.lock for as long as it lives; a second batch on the same file waits.
// The lock file is removed at the end; one that was removed while waiting is locked afresh.
class OutputLock {
 public:
  explicit OutputLock(const std::string& path) : path_(path + ".lock") {
    for (;;) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) throw InputError(path_ + ": cannot create the lock file");
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        std::cerr << "[episodes] " << path << " is being written by another trigrasp; waiting\n";
        if (::flock(fd_, LOCK_EX) != 0) throw InputError(path_ + ": cannot lock");
      }
      struct stat held, named;
      if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 &&
          held.st_ino == named.st_ino && held.st_dev == named.st_dev)
        return;
      ::close(fd_);  // the holder removed it while we waited: lock the new one
    }
  }
  ~OutputLock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

void WriteAll(const std::string& path, const std::map<std::uint64_t, std::string>& records) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    for (const auto& [seed, line] : records) out << line << "\n";
  });
}

std::string FormatSeconds(double s) {
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  }
  return buf;
}

}  // namespace

int RunEpisodes(const EpisodeBatch& batch,
                const std::function<nlohmann::json(std::uint64_t seed)>& run_episode) {
  if (batch.episodes < 1) {
    throw InputError("--episodes: must be at least 1, got " + std::to_string(batch.episodes));
  }
  if (batch.first_seed >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(batch.episodes - 1)) {
    throw InputError("--seed " + std::to_string(batch.first_seed) + " --episodes " +
                     std::to_string(batch.episodes) + ": the seeds would pass " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()));
  }
  const bool to_stdout = batch.out_path.empty() || batch.out_path == "-";
  const std::string out_path = to_stdout ? batch.out_path : ResolveOutputPath(batch.out_path);
  std::unique_ptr<OutputLock> output_lock;
  std::map<std::uint64_t, std::string> records;
  const nlohmann::json provenance = Provenance(batch);
  auto run = [&](std::uint64_t seed) {
    nlohmann::json record = run_episode(seed);
    record["seed"] = seed;
    record["provenance"] = provenance;
    return record;
  };
  // The first episode, computed before any record is reused, tells this run's identity.
  std::optional<std::pair<std::uint64_t, nlohmann::json>> first;
  if (!to_stdout) {
    output_lock = std::make_unique<OutputLock>(out_path);
    if (!batch.force) records = ReadFinished(out_path);
    if (!records.empty()) {
      std::uint64_t seed = batch.first_seed;
      for (long e = 0; e < batch.episodes && records.count(seed); ++e) ++seed;
      if (seed >= batch.first_seed + static_cast<std::uint64_t>(batch.episodes))
        seed = batch.first_seed;
      first.emplace(seed, run(seed));
      const nlohmann::json here = Identity(first->second);
      for (const auto& [s, line] : records) {
        const nlohmann::json there = Identity(nlohmann::json::parse(line));
        if (here != there)
          throw InputError(batch.out_path + ": holds episodes of another run (" +
                           Difference(here, there) + ", seed " + std::to_string(s) +
                           "); use another --out, or --force to recompute them");
      }
      if (records.count(seed)) first.reset();  // it was there already, and is the same
    }
    WriteAll(out_path, records);  // drop a torn line (or, with --force, everything) first
  }
  std::vector<std::uint64_t> todo;
  for (long e = 0; e < batch.episodes; ++e) {
    const std::uint64_t seed = batch.first_seed + static_cast<std::uint64_t>(e);
    if (!records.count(seed)) todo.push_back(seed);
  }
  const long total = batch.episodes;
  const long already = total - static_cast<long>(todo.size());
  std::ofstream append;
  if (!to_stdout && !todo.empty()) {
    append.open(out_path, std::ios::app);
    if (!append) throw InputError(batch.out_path + ": cannot write");
  }

  std::mutex mutex;
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  long done = already;
  const auto t0 = Clock::now();
  auto last_report = t0;
  const std::string label = batch.label.empty() ? "episodes" : batch.label;
  auto report = [&](bool final) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const long fresh = done - already;
    const long left = total - done;
    std::string eta = fresh > 0 ? FormatSeconds(elapsed / fresh * left) : "?";
    std::cerr << "[" << label << "] " << done << "/" << total << " episodes, elapsed "
              << FormatSeconds(elapsed) << (final ? "" : ", ETA " + eta) << "\n";
  };

  auto worker = [&] {
    for (size_t i = next++; i < todo.size(); i = next++) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (error) return;
      }
      nlohmann::json record;
      try {
        record = first && first->first == todo[i] ? first->second : run(todo[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
      const std::string line =
          record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::lock_guard<std::mutex> lock(mutex);
      records[todo[i]] = line;
      if (append.is_open()) {
        append << line << "\n";
        append.flush();
      }
      ++done;
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= 2.0) {
        last_report = now;
        report(false);
      }
    }
  };
  int threads =
      batch.threads > 0 ? batch.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(todo.size())));
  RunOnThreads(threads, worker);
  if (append.is_open()) append.close();
  if (error) std::rethrow_exception(error);

  if (to_stdout) {
    for (const auto& [seed, line] : records) std::cout << line << "\n";
    std::cout.flush();
  } else {
    WriteAll(out_path, records);
  }
  if (total > 1 || !to_stdout) report(true);
  return 0;
}

int RunEpisodesOf(const OutputOptions& output, std::uint64_t seed, int threads,
                  const std::string& label, const std::vector<std::string>& inputs,
                  const EpisodeFn& episode,
                  const std::function<std::string(const nlohmann::json&)>& summary) {
  if (output.episodes > 0) {
    EpisodeBatch batch;
    batch.out_path = output.out;
    batch.episodes = output.episodes;
    batch.first_seed = seed;
    batch.threads = threads;
    batch.label = label;
    batch.inputs = inputs;
    batch.force = output.force;
    // The batch spreads the episodes over the threads, so each episode plans on one.
    return RunEpisodes(batch, [&](std::uint64_t s) { return episode(s, 1); });
  }
  const nlohmann::json record = episode(seed, threads);
  WriteResult(output.out, record.dump(2) + "\n");
  if (summary) std::cerr << summary(record) << "\n";
  return 0;
}

}  // namespace trigrasp::app

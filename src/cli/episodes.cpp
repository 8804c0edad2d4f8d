#include "cli/episodes.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Records already in `path`, by seed. A line that does not parse (the torn last line of an
// interrupted run) or has no seed is dropped.
std::map<std::uint64_t, std::string> ReadFinished(const std::string& path) {
  std::map<std::uint64_t, std::string> done;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("seed") && j["seed"].is_number_unsigned()) {
      done[j["seed"].get<std::uint64_t>()] = line;
    }
  }
  return done;
}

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
  const bool to_stdout = batch.out_path.empty() || batch.out_path == "-";
  std::map<std::uint64_t, std::string> records;
  if (!to_stdout) {
    records = ReadFinished(batch.out_path);
    WriteAll(batch.out_path, records);  // drop a torn line before appending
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
    append.open(batch.out_path, std::ios::app);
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
        record = run_episode(todo[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
      record["seed"] = todo[i];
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
    WriteAll(batch.out_path, records);
  }
  if (total > 1 || !to_stdout) report(true);
  return 0;
}

}  // namespace trigrasp::cli

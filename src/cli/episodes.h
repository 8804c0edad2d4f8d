#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace trigrasp::cli {

// A batch of independent episodes, one per seed: seeds first_seed .. first_seed + episodes - 1.
struct EpisodeBatch {
  std::string out_path;  // JSON Lines, one record per episode; "" or "-" for stdout
  long episodes = 1;
  std::uint64_t first_seed = 1;
  int threads = 0;    // episodes run in parallel, each on one thread; 0: all cores
  std::string label;  // shown in the progress line
};

// Runs run_episode(seed) for every seed of the batch that out_path does not already hold (a
// record whose "seed" field matches), so an interrupted batch, rerun, keeps every finished
// episode and computes only the rest. Each finished record gets a "seed" field, is appended as
// one line and flushed; a torn last line from an interrupted run is dropped first. At the end
// the file is rewritten atomically in seed order. Progress (done / total, elapsed, ETA) goes to
// stderr. An episode that throws InputError aborts the batch with that error; other records are
// kept. Returns the exit code (0).
int RunEpisodes(const EpisodeBatch& batch,
                const std::function<nlohmann::json(std::uint64_t seed)>& run_episode);

}  // namespace trigrasp::cli

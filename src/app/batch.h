#pragma once

// Batches of episodes, one per seed, resumable from the JSON Lines file they write, and what a
// planning command runs: one episode or a batch.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/planning_options.h"

namespace trigrasp::app {

// A batch of independent episodes, one per seed: seeds first_seed .. first_seed + episodes - 1.
struct EpisodeBatch {
  std::string out_path;  // JSON Lines, one record per episode; "" or "-" for stdout
  long episodes = 1;
  std::uint64_t first_seed = 1;
  int threads = 0;    // episodes run in parallel, each on one thread; 0: all cores
  std::string label;  // shown in the progress line
  // The files the episodes read (the mesh, a patch or cloud file): with the code of this build,
  // their content hashes go into every record's "provenance".
  std::vector<std::string> inputs;
  bool force = false;  // --force: recompute every episode, whatever out_path holds
};

// Runs run_episode(seed) for every seed of the batch that out_path does not already hold, so an
// interrupted batch, rerun, keeps every finished episode and computes only the rest. A record is
// reused only when it comes from the same run: the same "planner", the same "settings" (but for
// the thread count) and the same "provenance" (the content of each input, the build of
// trigrasp); the batch computes its first episode to learn its own, and when a record in
// out_path differs it refuses, naming the difference, unless `force` (which recomputes all).
// Each finished record gets "seed" and "provenance" fields, is appended as one line and
// flushed; a torn last line from an interrupted run is dropped first. At the end the file is
// rewritten atomically in seed order. Progress (done / total, elapsed, ETA) goes to stderr.
//
// out_path is written only when it is absent, empty or a results file (every line but a torn
// last one a record with a seed); a symbolic link is written through to its target; a second
// batch on the same file waits for the first (a lock on PATH.lock, removed at the end) and then
// adds its own episodes to the first one's. An episode that throws InputError aborts the batch
// with that error; other records are kept. Returns the exit code (0).
int RunEpisodes(const EpisodeBatch& batch,
                const std::function<nlohmann::json(std::uint64_t seed)>& run_episode);

// One episode's record, for the seed and the planner threads given.
using EpisodeFn = std::function<nlohmann::json(std::uint64_t seed, int threads)>;

// What a planning command runs: one episode (this seed on this many threads) whose record goes to
// output.out (WriteResult) or stdout, with summary(record) on stderr when a summary is given; or,
// with output.episodes N, the batch of seeds seed .. seed+N-1 as JSON Lines (RunEpisodes: one
// thread per episode, resumable with output.out). `label` names the batch in its progress line,
// `inputs` are the files it reads (for the provenance). Returns the exit code.
int RunEpisodesOf(const OutputOptions& output, std::uint64_t seed, int threads,
                  const std::string& label, const std::vector<std::string>& inputs,
                  const EpisodeFn& episode,
                  const std::function<std::string(const nlohmann::json&)>& summary = nullptr);

}  // namespace trigrasp::app

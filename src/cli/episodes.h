#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace trigrasp::cli {

// FNV-1a (64 bits) of a file's bytes as 16 hex digits; "" when it cannot be read. What a batch's
// provenance and a record's mesh_hash say of an input file.
std::string FileHash(const std::string& path);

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

}  // namespace trigrasp::cli

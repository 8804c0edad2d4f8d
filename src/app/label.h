#pragma once

// `trigrasp label` (target trigrasp_app_label, which links libhdf5): grasp labels for a whole data
// set, one HDF5 file per object (label_store.h), resumable, sharded; and the merge of the shards.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "app/options.h"
#include "app/planning_options.h"
#include "app/robust.h"

namespace trigrasp::app {

// The section of the data set's own options.
inline constexpr const char* kDataSetSection = "The data set";

// The planners that label a data set, by the names of their commands.
const std::vector<std::string>& LabelPlanners();  // "plan", "plan-jaw", "sample"

// What label adds to its planner's options.
struct DataSetOptions {
  std::string out;         // the folder of the labels
  long grasps = 0;         // grasps per object; 0: DefaultGrasps (200 for the jaw, 100 otherwise)
  double negatives = 0.3;  // the share of negatives asked for, in [0, 1]
  double min_distance = 0.02;  // no two grasps closer than this times rho (label_grasps.h)
  double min_pfc = 0.5;        // with robust samples: a positive's least pfc
  RobustOptions robust;
  std::string planner;    // one of LabelPlanners()
  std::string shard;      // "K/N"; "" for the environment's (Slurm's) or 1/1
  std::string merge;      // a folder whose shards to merge
  bool simulate = false;  // every labelled grasp checked in physics (grasps/held, grasps/q_sim)
};

// Whether this build can check labels in physics (label --simulate: MuJoCo was found).
bool LabelCanSimulate();

// The options of every planner: the chosen one's are set.
struct LabelSetup {
  DataSetOptions data;
  PlanSetup plan;
  JawSetup jaw;  // plan-jaw's labels are its episodes: its set-up before the options
  SampleSetup sample;
};

// label's options with `planner`, bound to *setup: the data set's, then those of the planner's
// command that apply to a data set (none of the files and records of its own output), the seed
// and the threads said of a data set. Throws OptionError naming "planner" for a planner that is
// not one of LabelPlanners().
OptionTable LabelTable(const std::string& planner, LabelSetup* setup);

// The shard a run labels: the K-th (0-based k) of n parts of the object list.
struct Shard {
  int k = 0;
  int n = 1;
};

// `text` as K/N (1 <= K <= N); InputError "expected K/N with 1 <= K <= N, got 'x'".
Shard ParseShard(const std::string& text);

// The shard of the options (data.shard), else of Slurm's SLURM_ARRAY_TASK_ID (0-based) and
// SLURM_ARRAY_TASK_COUNT when set, else 1/1.
Shard ShardOfRun(const DataSetOptions& data);

// Labels the objects of `input` (a folder: every .off, .obj, .stl and .ply below it, in the order
// of their paths; or a manifest: a path and optionally a scale per line) of the run's shard into
// the folder setup.data.out: DIR/objects/NAME.h5, DIR/shards/index-K-of-N.jsonl and
// run-K-of-N.json, and with one shard DIR/index.jsonl (MergeShards). A rerun keeps the objects
// finished with the same settings and mesh. `threads` grasps are labelled at once. When `stop`
// turns true the object under way is discarded and the run ends with exit code 130. Progress goes
// to stderr. Returns the exit code. Throws InputError for an input or a folder it refuses.
int LabelDataSet(const std::string& input, const LabelSetup& setup, int threads,
                 const std::atomic<bool>& stop);

// Checks that the shards of `dir` (DIR/shards/run-K-of-N.json) ran on one list with one set of
// settings and that every object was labelled exactly once, and writes DIR/index.jsonl. Throws
// InputError naming what is wrong. Returns the exit code (0).
int MergeShards(const std::string& dir);

}  // namespace trigrasp::app

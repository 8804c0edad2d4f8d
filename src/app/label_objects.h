#pragma once

// The objects of a data set as `trigrasp label` lists and shards them, and the merge of its
// shards' indexes (label.h): the parts of the labeller that know the input and the folder's
// layout, not the planner.

#include <string>
#include <vector>

#include "app/label.h"

namespace trigrasp::app::label {

struct Object {
  std::string name;  // as the input lists it: a path relative to the folder, or the manifest's
  std::string path;  // the file to read
  double scale = 1.0;
  long triangles = 0;  // for balancing the shards (0 when the file cannot be read)
  double cost = 0.0;   // the estimated cost of labelling it (EstimatedCost)
};

// The meshes of a folder (every .off, .obj, .stl and .ply below it, in the order of their paths)
// or a manifest (one mesh per line, a path relative to the manifest's folder and optionally a
// scale; '#' starts a comment). Throws InputError for an input that lists no mesh, or one twice.
std::vector<Object> ListObjects(const std::string& input);

// The file name of an object's labels: its name with '/' as "__", and characters a file name
// should not hold as '_'.
std::string FileStem(const std::string& name);

// The triangles of a mesh file's polygons (0 when it cannot be read), for balancing the shards.
long CountTriangles(const std::string& path);

// The estimated cost of labelling an object of `triangles` triangles with `grasps` grasps of
// `robust_samples` robust samples each, in units of one evaluation of a grasp:
//   grasps (1 + robust_samples) (1 + log2(2 + triangles) / 8) + triangles / 100,
// the grasps' evaluations, each with AABB-tree queries that grow as log2 of the triangles, plus
// the mesh's reading, repair and trees, linear in its triangles (the constants are those that
// fit the labelling times of Debian's CGAL meshes with plan-jaw). A file that cannot be read as
// a mesh (0 triangles) costs 0: it is refused at once.
double EstimatedCost(long triangles, long grasps, long robust_samples);

// The objects of shard k (0-based) of n by longest processing time first: the list in order of
// falling Object::cost (then list order), each to the shard with the least cost so far (the
// lowest shard on a tie); returned in list order. Deterministic: it depends on the costs alone.
std::vector<int> ShardObjects(const std::vector<Object>& objects, int k, int n);

// DIR/shards/index-K-of-N.jsonl.
std::string ShardIndexPath(const std::string& dir, const Shard& s);

// "h:mm:ss".
std::string Clock(double seconds);

}  // namespace trigrasp::app::label

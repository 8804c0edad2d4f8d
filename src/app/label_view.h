#pragma once

// `trigrasp view` of a labels file (label_store.h): the object's mesh found from the file (or
// given), its best grasps by the documented key, each jaw grasp as the gripper with its palm and
// each n-finger grasp as its contacts, in one page of app/view.h.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/label_store.h"
#include "app/mesh_input.h"
#include "app/view.h"

namespace trigrasp::app {

// The mesh a labels file was made on: `mesh_path` when given, else LABEL_ROOT/FILE (FILE when it
// is absolute), read as the run read it (its scale and loader settings). Throws InputError
// "LABELS: why" when it cannot be read or its hash is not the file's mesh_hash.
MeshInput LoadLabelMesh(const LabelFile& labels, const std::string& labels_path,
                        const std::string& mesh_path);

// The grasps a page draws, by index: the `top` best positives, then with `negatives` the `top`
// best negatives. Best: the larger pfc when the file has robust scores (robust_samples > 0),
// then the larger Q under the run's contact type (q_soft for soft contacts, else q), then the
// lower index; a NaN key ranks last.
std::vector<long> TopGrasps(const LabelFile& labels, long top, bool negatives);

// The page's data of a labels file (PageData's fields; the grasps in "grasps").
nlohmann::json LabelPageData(const LabelFile& labels, const MeshInput& input,
                             const std::string& labels_path, const ViewOptions& options);

}  // namespace trigrasp::app

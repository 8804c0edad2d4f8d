// `trigrasp view`: one self-contained HTML page of a result (the mesh, the contacts with their
// normals and friction cones, the paths, a jaw's fingers), three.js inlined, nothing fetched.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/view.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp = R"(usage: trigrasp view MESH RESULT [--out FILE] [--episode SEED]
       trigrasp view [MESH] LABELS.h5 [--top K] [--negatives] [--out FILE]

Writes one HTML page that shows a result on its mesh and works offline, from a file:// URL:
everything is inlined (three.js with its OrbitControls, the mesh, the result), and the page
makes no network request of any kind. RESULT is a record of `plan`, `plan-jaw`, `sample`,
`smooth` or `plan-cloud` (their JSON output), or a JSON Lines file of such records, of which
--episode picks one by its seed.

The page shows the mesh shaded, each contact as a blue marker with its outward normal and its
friction cone (a translucent cone of half angle atan(mu), the run's mu), the contact paths when
the result has them (--trace: red lines, each start cyan, as in Fig. 6), a jaw's gripper
(plan-jaw: its two fingers open at max_width and its palm behind them, the boxes of
docs/formats.md's "Grasp frames"), and a panel with q, force closure, evaluations, time, seed
and the settings. What the mesh hides of a marker or a path is drawn pale through it (pale
blue, cyan, red), so that a contact on the far side shows as behind. The panel rounds for
reading (q to 4 significant digits, a time in ms, from 10 s on in s, lengths in mesh units,
counts with thousands separators); the page's data keeps the exact values. Mouse: drag to
orbit, wheel to zoom, right drag to pan. Keys: w wireframe, c cones, p paths, f fingers (and
grippers).
The initial camera looks at the centre of the bounding box of the mesh (and of the grippers
drawn) from the direction (1, -1.4, 0.9), z up, with a 40 degree field of view.

A result made on another mesh (its mesh_hash, or when it has none its triangle count and its
contacts' positions, differ from MESH's) is refused.

A labels file of `trigrasp label` (OUT/objects/NAME.h5) shows the object's best --top K
positives (default 10), green, and with --negatives its K best negatives too, red: the best by
pfc when the file has robust scores, then by Q under the run's contact type (q_soft for soft
contacts, else q), then by index. A jaw grasp is drawn as its gripper (fingers and palm, from
the run's settings), an n-finger grasp as its contacts joined by lines. The mesh is the file's
object: FILE under LABEL_ROOT (its object@file and object@label_root), read with its recorded
scale (object@scale: the unit's times the manifest's) and loader settings; MESH gives it
explicitly (it must have the file's mesh_hash). An HDF5 file that is not a labels file is
refused. The default page is LABELS with .html for its extension.

)";

#ifndef TRIGRASP_BUILT_LABEL
#define TRIGRASP_BUILT_LABEL 0
#endif

// A labels file is drawn by trigrasp-label (which links libhdf5), beside this executable: this
// process becomes `trigrasp-label --view ARGS`.
int ViewLabels(const std::string& labels_path, const std::vector<std::string>& argv) {
  if (!TRIGRASP_BUILT_LABEL) {
    throw InputError(labels_path +
                     ": a labels file (HDF5) is read by trigrasp label, which is not built into "
                     "this trigrasp (configure with -DTRIGRASP_BUILD_LABEL=ON, which needs "
                     "libhdf5-dev)");
  }
  const std::string path = OwnFolder() + "/trigrasp-label";
  if (::access(path.c_str(), X_OK) != 0) {
    throw InputError(labels_path + ": " + path +
                     " is missing (it reads labels files; build or install it again)");
  }
  std::vector<std::string> words = {path, "--view"};
  words.insert(words.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (std::string& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  std::cout.flush();
  ::execv(path.c_str(), args.data());
  throw InputError("cannot run " + path + " (" + std::strerror(errno) + ")");
}

int RunView(const std::vector<std::string>& argv) {
  app::ViewOptions view;
  app::OptionTable options = app::ViewTable(&view);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help();
    return 0;
  }
  const std::vector<std::string>& positionals = args.positionals();
  if ((positionals.size() == 1 || positionals.size() == 2) &&
      app::LooksLikeHdf5(positionals.back())) {
    return ViewLabels(positionals.back(), argv);
  }
  if (positionals.size() == 1 && positionals[0].size() > 3 &&
      positionals[0].compare(positionals[0].size() - 3, 3, ".h5") == 0) {
    std::ifstream probe(positionals[0]);
    throw InputError(positionals[0] + (probe
                                           ? ": not an HDF5 file (a labels file of trigrasp label)"
                                           : ": cannot read the labels file"));
  }
  if (positionals.size() != 2) {
    throw InputError(
        "expected MESH and RESULT, or a labels file LABELS.h5 (see trigrasp view --help)");
  }
  if (view.top) throw InputError("--top: only for a labels file (HDF5)");
  if (view.negatives) throw InputError("--negatives: only for a labels file (HDF5)");
  return flags.Run([&] {
    const std::string bundle = ReadViewerAsset();
    const std::string& result_path = positionals[1];
    const nlohmann::json record = app::ReadResultRecord(result_path, view.episode);
    // The mesh as the result's command read it: its unit and loader choices are in its settings.
    const app::MeshInput input =
        app::LoadMeshInput(positionals[0], "", app::RecordMeshOptions(record, result_path));
    app::CheckSameMesh(record, input, result_path);
    const std::string out = view.out.empty() ? app::DefaultPagePath(result_path) : view.out;
    const nlohmann::json data = app::PageData(record, input, result_path);
    const std::string page = app::ViewPage(data, bundle);
    app::WriteViewPage(out, page);
    std::cerr << "wrote " << out << " (" << page.size() / 1024 << " KiB, " << input.mesh.num_faces()
              << " triangles, " << record["contacts"].size() << " contacts)\n";
    return 0;
  });
}

}  // namespace

TRIGRASP_COMMAND(view, "view", kMeshesAndGrasps,
                 "a result as one self-contained web page (three.js, offline)", RunView);

}  // namespace trigrasp::cli

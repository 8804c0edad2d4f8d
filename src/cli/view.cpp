// `trigrasp view`: one self-contained HTML page of a result (the mesh, the contacts with their
// normals and friction cones, the paths, a jaw's fingers), three.js inlined, nothing fetched.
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

Writes one HTML page that shows a result on its mesh and works offline, from a file:// URL:
everything is inlined (three.js with its OrbitControls, the mesh, the result), and the page
makes no network request of any kind. RESULT is a record of `plan`, `plan-jaw`, `sample`,
`smooth` or `plan-cloud` (their JSON output), or a JSON Lines file of such records, of which
--episode picks one by its seed.

The page shows the mesh shaded, each contact as a blue marker with its outward normal and its
friction cone (a translucent cone of half angle atan(mu), the run's mu), the contact paths when
the result has them (--trace: red lines, each start cyan, as in Fig. 6), a jaw's two fingers
(plan-jaw), and a panel with q, force closure, evaluations, time, seed and the settings. What
the mesh hides of a marker or a path is drawn pale through it (pale blue, cyan, red), so that a
contact on the far side shows as behind. The panel rounds for reading (q to 4 significant
digits, a time in ms, from 10 s on in s, lengths in mesh units, counts with thousands
separators); the page's data keeps the exact values. Mouse: drag to orbit, wheel to zoom, right
drag to pan. Keys: w wireframe, c cones, p paths, f fingers.
The initial camera looks at the centre of the mesh's bounding box from the direction
(1, -1.4, 0.9), z up, with a 40 degree field of view.

A result made on another mesh (its mesh_hash, or when it has none its triangle count and its
contacts' positions, differ from MESH's) is refused.

)";

// The asset built from src/viewer with three.js (npm) beside trigrasp: BIN/../share/trigrasp.
std::string ViewerAssetPath() {
  const std::string bin = OwnFolder();
  if (bin.empty()) {
    throw InputError(std::string("cannot find the folder of trigrasp: ") + std::strerror(errno));
  }
  return bin.substr(0, bin.find_last_of('/')) + "/share/trigrasp/viewer.js";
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
  if (args.positionals().size() != 2) {
    throw InputError("expected MESH and RESULT (see trigrasp view --help)");
  }
  return flags.Run([&] {
    const std::string asset_path = ViewerAssetPath();
    std::ifstream probe(asset_path);
    if (!probe) {
      throw InputError("the viewer asset " + asset_path +
                       " is missing: it is built from three.js when Node.js and npm are "
                       "installed (apt-get install nodejs npm), then cmake --build again");
    }
    const std::string& result_path = args.positionals()[1];
    const nlohmann::json record = app::ReadResultRecord(result_path, view.episode);
    // The mesh as the result's command read it: its unit and loader choices are in its settings.
    const app::MeshInput input =
        app::LoadMeshInput(args.positionals()[0], "", app::RecordMeshOptions(record, result_path));
    app::CheckSameMesh(record, input, result_path);
    const std::string out = view.out.empty() ? app::DefaultPagePath(result_path) : view.out;
    const nlohmann::json data = app::PageData(record, input, result_path);
    const std::string page = app::ViewPage(data, app::ReadFileText(asset_path, "the viewer asset"));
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

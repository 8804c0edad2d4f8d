// `trigrasp view` of a labels file, in trigrasp-label (which links libhdf5): `trigrasp view`
// becomes `trigrasp-label --view ARGS` when its RESULT is an HDF5 file (app/label_view.h).
#include "cli/view_labels.h"

#include <iostream>
#include <string>
#include <vector>

#include "app/label_store.h"
#include "app/label_view.h"
#include "app/view.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {

int RunLabelView(const std::vector<std::string>& argv) {
  app::ViewOptions view;
  app::OptionTable options = app::ViewTable(&view);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  const std::vector<std::string>& positionals = args.positionals();
  if (positionals.empty() || positionals.size() > 2) {
    throw InputError("expected [MESH] LABELS.h5 (see trigrasp view --help)");
  }
  if (view.episode) throw InputError("--episode: only for a JSON Lines RESULT");
  return flags.Run([&] {
    const std::string bundle = ReadViewerAsset();
    const std::string& labels_path = positionals.back();
    const app::LabelFile labels = app::ReadLabelFile(labels_path);
    const app::MeshInput input =
        app::LoadLabelMesh(labels, labels_path, positionals.size() == 2 ? positionals[0] : "");
    const nlohmann::json data = app::LabelPageData(labels, input, labels_path, view);
    const std::string out = view.out.empty() ? app::DefaultPagePath(labels_path) : view.out;
    const std::string page = app::ViewPage(data, bundle);
    app::WriteViewPage(out, page);
    std::cerr << "wrote " << out << " (" << page.size() / 1024 << " KiB, " << input.mesh.num_faces()
              << " triangles, " << data["grasps"].size() << " of " << labels.grasps << " grasps)\n";
    return 0;
  });
}

}  // namespace trigrasp::cli

// `trigrasp info MESH`: what the mesh core sees in a mesh file, as one JSON object.
#include <iostream>
#include <string>
#include <vector>

#include "app/mesh_input.h"
#include "app/records.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp = R"(usage: trigrasp info MESH [OPTIONS]

Loads MESH (.off, .obj, .stl or .ply; scaled to metres by --units; repaired unless --strict:
polygons triangulated, duplicated vertices merged, boundary vertices merged within a tolerance,
degenerate and repeated faces dropped, non-manifold edges and vertices split, faces oriented
consistently and outward) and prints one JSON object:

  vertices, triangles     counts after repair and triangulation
  closed                  true when no edge is a boundary edge
  boundary_edges          edges with a face on one side only
  components              edge-connected components
  non_manifold_edges      always 0 (such edges are split, or with --strict refused)
  non_manifold_vertices   vertices whose faces form several fans (split apart)
  degenerate_faces        zero-area faces dropped
  orientation_ambiguous   open components (sheets) with no inside to face away from:
                          oriented along their summed area vector instead
  area, volume            surface area; enclosed volume (null when the mesh is open)
  out_of_range            present when area or volume is beyond double's range (a mesh
                          with coordinates beyond about 1e154 or below 1e-154): the
                          names of those fields, which are then null
  center_of_mass          volume centroid when closed, area centroid otherwise
  center_of_mass_basis    "volume", "volume_filled_holes" (--fill-holes closed every hole)
                          or "area" (the surface's centroid)
  max_radius              largest vertex distance from center_of_mass
  bbox                    {"min": [x, y, z], "max": [x, y, z]}
  patches                 number of patches, when NAME.patches.json sits beside MESH
  units, scale            the unit read and the scale to metres it gave
  repairs                 what the loader repaired, skipped and closed, counted
  notes                   present for an open mesh: its centre of mass, and so the torque
                          origin of the planning commands, are those of an open surface

)";

constexpr const char* kFooter = R"(
Bad input: one line 'trigrasp: error: FILE: reason' on stderr, exit code 2.
)";

int RunInfo(const std::vector<std::string>& argv) {
  app::MeshInputOptions options;
  app::OptionTable table = app::MeshInputTable(&options);
  const FlagTable flags(&table);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kFooter;
    return 0;
  }
  if (args.positionals().size() != 1)
    throw InputError("info: expected one mesh file, got " +
                     std::to_string(args.positionals().size()) + " (see trigrasp info --help)");
  flags.Validate(args);
  std::cout << app::MeshInfoJson(app::LoadMeshInput(args.positionals()[0], "", options)).dump(2)
            << "\n";
  return 0;
}

}  // namespace

TRIGRASP_COMMAND(info, "info", kMeshesAndGrasps,
                 "print what the mesh core sees in a mesh file (JSON)", RunInfo);

}  // namespace trigrasp::cli

#include "cli/info_json.h"

#include <cmath>
#include <string>
#include <vector>

namespace trigrasp::cli {
namespace {

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::ordered_json MeshInfoJson(const MeshInput& input) {
  const TriangleMesh& mesh = input.mesh;
  const MeshDiagnostics& d = mesh.diagnostics();
  nlohmann::ordered_json out;
  out["vertices"] = mesh.num_vertices();
  out["triangles"] = mesh.num_faces();
  out["closed"] = mesh.closed();
  out["boundary_edges"] = d.boundary_edges;
  out["components"] = d.components;
  out["non_manifold_edges"] = 0;
  out["non_manifold_vertices"] = d.non_manifold_vertices;
  out["degenerate_faces"] = d.degenerate_faces_dropped;
  out["orientation_ambiguous"] = d.orientation_ambiguous;
  // A mesh with coordinates near the ends of double's range is planned on (Q is scale-free), but
  // its area and volume may not be representable: say so rather than print 0 or infinity.
  std::vector<std::string> out_of_range;
  const auto value = [&](const char* name, double x) -> nlohmann::ordered_json {
    if (std::isfinite(x) && x != 0.0) return x;
    out_of_range.push_back(name);
    return nullptr;
  };
  out["area"] = value("area", mesh.area());
  out["volume"] = mesh.volume() ? value("volume", *mesh.volume()) : nullptr;
  out["center_of_mass"] = Vec(mesh.center_of_mass());
  out["max_radius"] = mesh.max_radius();
  out["bbox"] = {{"min", Vec(mesh.bbox_min())}, {"max", Vec(mesh.bbox_max())}};
  if (!out_of_range.empty()) out["out_of_range"] = out_of_range;
  if (input.patches_path) out["patches"] = input.patches.size();
  return out;
}

}  // namespace trigrasp::cli

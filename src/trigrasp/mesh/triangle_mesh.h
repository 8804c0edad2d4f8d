#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace trigrasp {

inline constexpr int kNoFace = -1;

// What was found and done while a mesh was built. Everything here is accepted by the planner;
// what it cannot walk on (non-manifold edges, non-finite coordinates, no faces) is refused with an
// InputError before a TriangleMesh exists.
struct MeshDiagnostics {
  int input_vertices = 0;
  int input_polygons = 0;
  int polygons_triangulated = 0;     // input polygons with more than 3 sides
  int degenerate_faces_dropped = 0;  // zero-area triangles removed
  int duplicate_vertices_merged = 0;
  int non_manifold_vertices = 0;  // vertices whose faces form more than one fan (split apart)
  int boundary_edges = 0;
  int components = 0;
  bool reoriented = false;          // some faces were flipped to make orientation consistent
  int duplicate_faces_dropped = 0;  // repeated triangles (same three vertices) removed
};

// A triangle mesh as the planner reads it: flat arrays, built once.
//
// Faces list vertex indices counter-clockwise seen from outside, so that
// (v2 - v1) x (v3 - v1) points outward. Local edge e of a face joins its local vertices e and
// (e + 1) % 3: edge 0 is v1v2 (alpha2 = 0), edge 1 is v2v3 (alpha1 + alpha2 = 1), edge 2 is v3v1
// (alpha1 = 0), in the SurfacePoint coordinates of design.md.
class TriangleMesh {
 public:
  // V  #V by 3 vertex positions
  // F  #F by 3 vertex indices, consistently oriented
  // patch_ids  empty, or #F patch ids (one per face)
  // Throws InputError for what the planner cannot use (see MeshDiagnostics); the neighbour
  // structure comes from a CGAL Surface_mesh built from these arrays.
  TriangleMesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids = {},
               MeshDiagnostics diagnostics = {});

  int num_vertices() const { return static_cast<int>(V_.rows()); }
  int num_faces() const { return static_cast<int>(F_.rows()); }

  const Eigen::MatrixX3d& vertices() const { return V_; }
  const Eigen::MatrixX3i& faces() const { return F_; }
  // #F by 3 outward unit normals.
  const Eigen::MatrixX3d& face_normals() const { return N_; }
  // #F face areas.
  const Eigen::VectorXd& face_areas() const { return A_; }
  // #F cumulative area fractions: area_cdf()(f) is the share of the area in faces 0..f; the last
  // entry is 1.
  const Eigen::VectorXd& area_cdf() const { return cdf_; }
  // #F entries: area_guide()[k] is the first face f with area_cdf()(f) > k / #F, so a search for
  // u in [k / #F, (k + 1) / #F) starts there and takes O(1) steps on average on any mesh size.
  const std::vector<int>& area_guide() const { return guide_; }
  // #F by 3: neighbours()(f, e) is the face across local edge e of face f, kNoFace on a boundary.
  const Eigen::MatrixX3i& neighbours() const { return adj_; }
  // Empty, or one patch id per face.
  const std::vector<int>& patch_ids() const { return patch_ids_; }

  bool closed() const { return diagnostics_.boundary_edges == 0; }
  double area() const { return area_; }
  // Enclosed volume, for a closed mesh only.
  std::optional<double> volume() const { return volume_; }
  // Volume centroid of a closed mesh, area centroid of an open one.
  const Eigen::Vector3d& center_of_mass() const { return com_; }
  // Largest distance from the centre of mass to a vertex.
  double max_radius() const { return max_radius_; }
  const Eigen::Vector3d& bbox_min() const { return bbox_min_; }
  const Eigen::Vector3d& bbox_max() const { return bbox_max_; }
  const MeshDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  Eigen::MatrixX3d V_;
  Eigen::MatrixX3i F_;
  Eigen::MatrixX3d N_;
  Eigen::VectorXd A_;
  Eigen::VectorXd cdf_;
  std::vector<int> guide_;
  Eigen::MatrixX3i adj_;
  std::vector<int> patch_ids_;
  double area_ = 0.0;
  std::optional<double> volume_;
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero();
  double max_radius_ = 0.0;
  Eigen::Vector3d bbox_min_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max_ = Eigen::Vector3d::Zero();
  MeshDiagnostics diagnostics_;
};

}  // namespace trigrasp

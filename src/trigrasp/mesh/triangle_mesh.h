#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "trigrasp/mesh/mesh_diagnostics.h"

namespace trigrasp {

inline constexpr int kNoFace = -1;

// What a mesh's centre of mass is the centroid of.
enum class CenterOfMassBasis {
  kVolume,             // the volume a closed mesh encloses
  kVolumeFilledHoles,  // the volume an open mesh encloses once its holes are closed
                       // (LoadOptions::fill_holes)
  kArea,               // the surface: an open mesh, or a closed one enclosing no volume
};

struct CleanTriangles;  // repair_soup.h

// A triangle mesh as the planner reads it: flat arrays, built once.
//
// Faces list vertex indices counter-clockwise seen from outside, so that
// (v2 - v1) x (v3 - v1) points outward. Local edge e of a face joins its local vertices e and
// (e + 1) % 3: edge 0 is v1v2 (alpha2 = 0), edge 1 is v2v3 (alpha1 + alpha2 = 1), edge 2 is v3v1
// (alpha1 = 0), in the SurfacePoint coordinates of docs/design.md ("Definitions").
class TriangleMesh {
 public:
  // V  #V by 3 vertex positions
  // F  #F by 3 vertex indices
  // patch_ids  empty, or #F patch ids (one per face)
  // RepairTriangles (repair_soup.h) with the default LoadOptions first, then the mesh of the
  // clean triangles: degenerate faces are dropped, non-manifold edges and vertices split, the
  // orientation made consistent and outward. Throws InputError for what the planner cannot use
  // (see MeshDiagnostics).
  TriangleMesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids = {},
               MeshDiagnostics diagnostics = {});
  // The mesh of triangles that are clean already (RepairPolygonSoup, RepairTriangles): it only
  // validates them and derives the rest (neighbours, normals, areas, centre of mass, radius).
  // Throws InputError when they are not clean: no faces, a non-finite coordinate, an index out
  // of range, a degenerate face, a non-manifold edge, an inconsistent orientation, a closed
  // mesh facing inward, hole faces out of range, or an extent beyond double's range. Hole faces
  // count for the volume and the centre of mass only when with the faces they close the mesh.
  explicit TriangleMesh(CleanTriangles clean);

  int num_vertices() const { return static_cast<int>(V_.rows()); }
  int num_faces() const { return static_cast<int>(F_.rows()); }

  const Eigen::MatrixX3d& vertices() const { return V_; }
  const Eigen::MatrixX3i& faces() const { return F_; }
  // #F by 3 outward unit normals.
  const Eigen::MatrixX3d& face_normals() const { return N_; }
  // #F face areas; infinite (or zero) where an area is beyond double's range, which only
  // coordinates beyond about 2^+-510 reach. Everything else the mesh derives is computed at a
  // power-of-two scale and is exact for any finite coordinates.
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
  // Empty, or per face the polygon of the input it came from (RepairPolygonSoup's face map).
  const std::vector<int>& source_polygons() const { return source_polygons_; }

  // No boundary edge (the faces the planner walks on; hole faces do not count).
  bool closed() const { return diagnostics_.boundary_edges == 0; }
  // Infinite or zero beyond double's range, as face_areas().
  double area() const { return area_; }
  // Enclosed volume, for a closed mesh (or one closed by its hole faces) only; infinite or zero
  // beyond double's range.
  std::optional<double> volume() const { return volume_; }
  // Volume centroid of a closed mesh (or of one closed by its hole faces), area centroid of an
  // open one and of a closed one that encloses no volume: center_of_mass_basis() says which.
  const Eigen::Vector3d& center_of_mass() const { return com_; }
  CenterOfMassBasis center_of_mass_basis() const { return com_basis_; }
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
  std::vector<int> source_polygons_;
  double area_ = 0.0;
  std::optional<double> volume_;
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero();
  CenterOfMassBasis com_basis_ = CenterOfMassBasis::kArea;
  double max_radius_ = 0.0;
  Eigen::Vector3d bbox_min_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max_ = Eigen::Vector3d::Zero();
  MeshDiagnostics diagnostics_;
};

}  // namespace trigrasp

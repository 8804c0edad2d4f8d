#pragma once

namespace trigrasp {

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
  bool reoriented = false;  // some faces were flipped (consistency, or to face outward)
  // Open components whose outward side the volume rule could not tell (sheets): oriented by
  // their summed area vector instead, or left as the file has them when that is zero too.
  int orientation_ambiguous = 0;
  int duplicate_faces_dropped = 0;  // repeated triangles (same three vertices) removed
};

}  // namespace trigrasp

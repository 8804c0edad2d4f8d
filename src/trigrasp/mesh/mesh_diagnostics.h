#pragma once

namespace trigrasp {

// What was found and done while a mesh was built. Everything here is accepted by the planner;
// what it cannot walk on (non-finite coordinates, no faces, and with LoadOptions::strict
// non-manifold edges) is refused with an InputError before a TriangleMesh exists.
struct MeshDiagnostics {
  int input_vertices = 0;
  int input_polygons = 0;             // the file's faces (polygons), short ones included
  int polygons_triangulated = 0;      // input polygons with more than 3 sides
  int degenerate_faces_dropped = 0;   // zero-area triangles removed
  int duplicate_vertices_merged = 0;  // points with the coordinates of an earlier one
  int non_manifold_vertices = 0;      // vertices whose faces form more than one fan (split apart)
  int boundary_edges = 0;
  int components = 0;
  bool reoriented = false;  // some faces were flipped (consistency, or to face outward)
  // Open components whose outward side the volume rule could not tell (sheets): oriented by
  // their summed area vector instead, or left as the file has them when that is zero too.
  int orientation_ambiguous = 0;
  int duplicate_faces_dropped = 0;  // repeated triangles (same three vertices) removed
  // Triangles listed twice as the wall between two solids glued there (each of its edges on two
  // faces besides its copies): the last copy removed too, which leaves the union's surface.
  int inner_faces_dropped = 0;

  // What was skipped: faces of fewer than 3 corners, and the line (l) and point (p) elements of
  // an OBJ file, which hold no surface.
  int faces_skipped_short = 0;
  int line_elements_ignored = 0;
  int point_elements_ignored = 0;
  // Boundary vertices merged into another one within merge_tolerance (LoadOptions), the
  // absolute distance that was used (0 when none was), and the non-manifold edges (more than two
  // faces) split apart so that every sheet meeting there is a manifold surface of its own, on
  // which the split edge is a boundary edge.
  int vertices_merged_within_tolerance = 0;
  double merge_distance = 0.0;
  int non_manifold_edges_split = 0;
  // Edges cut open (each a boundary edge of both its faces) where a surface is one-sided (a
  // Moebius band, a projective plane) and could not be oriented otherwise.
  int one_sided_edges_cut = 0;
  // Boundary loops of the faces, and those closed for the centre of mass (LoadOptions::
  // fill_holes).
  int holes = 0;
  int holes_filled = 0;
};

}  // namespace trigrasp

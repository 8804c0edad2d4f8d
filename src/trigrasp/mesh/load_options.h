#pragma once

// How a mesh is read and repaired (LoadMesh, ReadPolygonSoup, RepairPolygonSoup,
// RepairTriangles). The defaults repair what users' files have; `strict` keeps the refusals of a
// loader that repairs only what cannot change the surface.

#include <cfloat>
#include <string>

namespace trigrasp {

struct LoadOptions {
  // Boundary vertices closer than this times the largest absolute coordinate of the bounding
  // box are merged (after the exact merge of equal coordinates). Float32 spaces its values at
  // most FLT_EPSILON |x| apart, so 16 FLT_EPSILON (about 1.9e-6) catches seams whose two sides
  // were rounded to float32 separately, a few units in the last place apart, and stays far below
  // any feature a float32 file can hold. Only vertices on boundary edges move: a mesh that is
  // closed once equal coordinates are merged is never touched. 0: exact merging only.
  static constexpr double kDefaultMergeTolerance = 16.0 * FLT_EPSILON;
  // The holes fill_holes closes: those whose boundary is at most this share of the bounding
  // box's diagonal long (a missing patch of a scan, an unwelded cap), not the mouth of a cup or
  // a bowl, whose rim is about as long as the diagonal or longer.
  static constexpr double kDefaultMaxHolePerimeter = 0.5;

  // Today's refusals instead of the repairs: a face with fewer than 3 corners refuses the file,
  // a non-manifold edge refuses the mesh, and no vertices are merged within a tolerance.
  bool strict = false;
  // Relative to the bounding box's largest absolute coordinate, in [0, 1e-3]; 0: no tolerance
  // merge. Not used when strict.
  double merge_tolerance = kDefaultMergeTolerance;
  // Close the holes whose boundary is at most max_hole_perimeter times the bounding box's
  // diagonal long (CGAL's hole filling) for the centre of mass and the volume only: the faces the
  // planner walks on stay as they are. When every hole is closed so, the centre of mass is the
  // centroid of the closed volume (TriangleMesh::center_of_mass_basis says which it is).
  bool fill_holes = false;
  // In (0, inf).
  double max_hole_perimeter = kDefaultMaxHolePerimeter;
  // Every coordinate is multiplied by this as it is read, before the repairs (LoadMesh only): the
  // file's unit in metres (1e-3 for a file in millimetres), so that the mesh is in metres. Finite
  // and > 0. The tolerances above are relative, so a scale does not change what is repaired.
  double scale = 1.0;

  // False with the reason in *error (when not null) for a value out of its range.
  bool IsValid(std::string* error) const;
};

}  // namespace trigrasp

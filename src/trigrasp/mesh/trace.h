#pragma once

// A straight walk over a triangle mesh: the geodesic trace of a tangent vector.

#include <Eigen/Core>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

struct TraceResult {
  SurfacePoint end;                  // where the walk ended, always a valid point of the mesh
  double travelled = 0.0;            // the length walked (less than asked at a boundary)
  int crossings = 0;                 // edges crossed into a neighbouring face
  bool stopped_at_boundary = false;  // the walk met a boundary edge and stopped on it
  int first_edge = -1;  // the local edge of the start face the walk first met, -1 if none
};

// Walks `length` from `from` in the direction of `direction` projected into the face's plane:
// straight within each face and, at an edge, on into the neighbour across it with the direction
// unfolded about the edge (it keeps its angle to the edge, as on the flattened pair of faces).
// At a boundary edge of an open mesh it stops on the edge. Through a vertex exactly, it takes
// the edge of the lower local index (deterministic); a direction along an edge (to rounding)
// follows the edge, and a walk that keeps crossing edges at one vertex without advancing stops
// there. A zero direction or length stays put.
// Throws InputError for an invalid `from` or a non-finite direction or negative length.
//
// With `within_face`, the walk never leaves its face: at an edge it slides on along the edge
// (the direction projected onto it) and stops at the edge's end.
TraceResult TraceOnMesh(const TriangleMesh& mesh, const SurfacePoint& from,
                        const Eigen::Vector3d& direction, double length, bool within_face = false);

}  // namespace trigrasp

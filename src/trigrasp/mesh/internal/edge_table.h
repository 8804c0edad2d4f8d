#pragma once

// The edges of a triangle array: which faces meet on each, in plain arrays (no half-edge
// structure), for the repair and for the TriangleMesh's neighbours.

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace trigrasp::internal {

struct EdgeTable {
  int non_manifold = 0;                 // edges with more than two faces
  std::pair<int, int> example{-1, -1};  // the first of them in (lower, upper) vertex order
  std::vector<std::pair<int, int>> non_manifold_edges;  // all of them, (lower, upper), sorted
  bool consistent = true;  // every edge with two faces is run in opposite directions
  int boundary = 0;        // edges with one face
  // neighbours(f, e): the face across local edge e of face f (from F(f, e) to F(f, (e + 1) % 3)),
  // kNoFace on a boundary edge and on an edge with more than two faces.
  Eigen::MatrixX3i neighbours;
};

// Buckets the half-edges by their lower vertex (a counting sort), so linear in #F. F's indices
// must lie in [0, num_vertices).
EdgeTable BuildEdgeTable(const Eigen::MatrixX3i& F, int num_vertices);

// Vertices whose faces form more than one edge-connected fan (union-find over the corners of
// faces that share an edge). Needs a table without non-manifold edges.
int CountNonManifoldVertices(const Eigen::MatrixX3i& F, const EdgeTable& edges, int num_vertices);

// Boundary loops: the connected pieces of the graph of boundary edges (a loop through a vertex
// where two holes touch counts once). Needs a table without non-manifold edges.
int CountBoundaryLoops(const Eigen::MatrixX3i& F, const EdgeTable& edges, int num_vertices);

// Edge-connected components of the faces.
int CountComponents(const EdgeTable& edges);
// The component of each face, numbered 0, 1, ... in the order of their first faces.
std::vector<int> ComponentLabels(const EdgeTable& edges, int* count);

}  // namespace trigrasp::internal

#pragma once

// The checks that the repair and the TriangleMesh both make, in one place.

#include <Eigen/Core>
#include <vector>

namespace trigrasp::internal {

// Throws InputError for no faces, a number of patch ids other than #F, a non-finite coordinate
// or an index out of range, naming the first offending value.
void ValidateTriangleArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                            const std::vector<int>& patch_ids);

// Face f repeats a vertex or is flat: twice its area is below 1e-12 of its longest edge squared,
// so it has no reliable normal (and a contact on it no friction cone).
bool IsDegenerateFace(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f);

struct EdgeTable;

// Throws InputError "N non-manifold edge(s) (shared by more than two faces), e.g. the edge
// between vertices A and B" when the table has such edges.
void RefuseNonManifoldEdges(const EdgeTable& edges);

// The volume the faces enclose, signed (positive when they face outward), from signed tetrahedra
// on the mean of the vertices.
double SignedVolume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace trigrasp::internal

#pragma once

// The checks that the repair and the TriangleMesh both make, in one place.

#include <Eigen/Core>
#include <vector>

namespace trigrasp::internal {

// Throws InputError for no faces, a number of patch ids other than #F, a non-finite coordinate
// or an index out of range, naming the first offending value.
void ValidateTriangleArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                            const std::vector<int>& patch_ids);

// The edges b - a, c - a and c - b of face f (corners a, b, c) times 2^-scale. scale is 0, the
// edges as they are, unless their largest |component| is beyond 2^+-200; it then brings that
// component into [0.5, 1), so that squares and cross products of the edges stay in double's
// range for any finite coordinates. A power of two scales exactly: every decision made on the
// scaled edges is the one made on the edges themselves.
struct FaceEdges {
  Eigen::Vector3d ab, ac, bc;
  int scale = 0;
};
FaceEdges EdgesOfFace(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f);

// Face f repeats a vertex or is flat: twice its area is below 1e-12 of its longest edge squared,
// so it has no reliable normal (and a contact on it no friction cone). Decided on EdgesOfFace,
// so the same for the face at any scale.
bool IsDegenerateFace(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f);

// The exponent K with max |V| = x 2^K, x in [0.5, 1) (0 when V is zero or empty). V 2^-K has
// the same arithmetic as V, exactly scaled, with no product of coordinates out of range.
int CoordinateExponent(const Eigen::MatrixX3d& V);
// The same over the vertices the faces F use (unused vertices, e.g. of dropped faces, can be of
// any size and are not part of the object).
int CoordinateExponent(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
// V 2^-K, exactly (a power of two scales every double exactly, bar underflow of entries below
// 2^-1074 of the largest).
Eigen::MatrixX3d ScaledByPowerOfTwo(const Eigen::MatrixX3d& V, int K);

struct EdgeTable;

// Throws InputError "N non-manifold edge(s) (shared by more than two faces), e.g. the edge
// between vertices A and B" when the table has such edges.
void RefuseNonManifoldEdges(const EdgeTable& edges);

// The volume the faces enclose, signed (positive when they face outward), from signed tetrahedra
// on the mean of the faces' corners, in units of 2^(3K) for K = CoordinateExponent(V, F): its sign
// is right for any finite coordinates (the volume itself may be beyond double's range).
double SignedVolume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace trigrasp::internal

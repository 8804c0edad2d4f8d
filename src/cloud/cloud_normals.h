#pragma once

#include <Eigen/Core>
#include <string>

namespace trigrasp::cloud {

struct NormalOptions {
  // Neighbourhood of each normal (PCL NormalEstimation, a plane fit to the neighbours): the k
  // nearest points (the point included) when radius is 0, else every point within radius.
  int k = 16;
  double radius = 0.0;
  // Neighbours per point in the graph over which the orientation is propagated.
  int orient_k = 12;

  bool IsValid(std::string* error) const;
};

// #P by 3 unit normals of the cloud P (#P by 3), oriented outward by OrientNormalsOutward.
// Throws InputError for invalid options, fewer points than the neighbourhood needs (k, and at
// least 3 for a plane) or, with a radius, points with fewer than 3 neighbours within it.
Eigen::MatrixX3d EstimateNormals(const Eigen::MatrixX3d& P, const NormalOptions& options = {});

// Flips rows of N (#P by 3, unit normals of unknown sign) so that they point out of the closed
// surface that P samples, by propagating a consistent orientation along a minimum spanning tree
// of the orient_k-nearest-neighbour graph (Hoppe et al. 1992). A point takes the sign for which
// its normal agrees with its parent's after both are projected onto the plane perpendicular to
// the segment between them,
//   a_ij = n_i . n_j - (n_i . d_ij)(n_j . d_ij) >= 0,  d_ij = unit(p_j - p_i),
// which is Hoppe's n_i . n_j on a smooth patch and stays decisive across a sharp edge, where
// n_i . n_j is 0 (a cube's edge, a C shape's rim). The edge weight
//   w_ij = 1 - |a_ij| + (|d_ij . n_i| + |d_ij . n_j|) / 2
// prefers neighbours whose normals agree and that lie in each other's tangent plane, so the tree
// follows the surface and does not jump across a thin gap or wall, where the normals of the two
// sides are anti-parallel and d_ij is along them. Each connected component starts at its point
// of largest z, whose outward normal has a positive z component. Works on non-convex shapes (no
// centroid test).
void OrientNormalsOutward(const Eigen::MatrixX3d& P, int orient_k, Eigen::MatrixX3d* N);

// How far estimated unit normals are from the true ones: angles in degrees over all points
// (a flipped normal counts with its full angle, up to 180) and the share of normals pointing
// to the wrong side (dot product < 0).
struct NormalError {
  double mean_deg = 0.0;
  double max_deg = 0.0;
  double flipped_fraction = 0.0;
};
NormalError CompareNormals(const Eigen::MatrixX3d& estimated, const Eigen::MatrixX3d& truth);

}  // namespace trigrasp::cloud

#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/planner/grasp_surface.h"

namespace trigrasp::cloud {

struct CloudSurfaceOptions {
  // The candidate radius is r = S * step_radius * D, D the bounding-box diagonal of the cloud, so
  // a walk does not depend on the point density: at S = 0.5 (the start of every restart) a
  // finger looks 5% of the diagonal away. Once r is below the distance to the nearest neighbour
  // there are no candidates and the finger stops, as the triangle walker does when S -> 0.
  double step_radius = 0.1;
  // Neighbours whose estimated normal turns by more than this from the current point's are on
  // the other side of a thin wall (their normals are anti-parallel) and are never candidates.
  double max_normal_turn_deg = 120.0;

  bool IsValid(std::string* error) const;
};

// Algorithm 2 on a point cloud. A location is a CloudPoint, a point index. In place of Eqs. 5-10,
// which move the point by S along six directions 60 degrees apart in its triangle, the candidates
// are the cloud points nearest to the six targets p + r u_k, u_k = cos(k pi/3) t1 + sin(k pi/3) t2
// (k = 0..5, (t1, t2) = TangentFrame(n), n the estimated normal at p), chosen among the neighbours
// within radius r of p (PCL kd-tree radius search) that lie ahead along u_k ((q - p) . u_k > 0),
// without repeats and never p itself: up to 6 candidates, fewer where the radius holds few points.
// Candidates use no randomness.
class CloudSurface final : public CloudGraspSurface {
 public:
  // P  #P by 3 positions; N  #P by 3 outward unit normals. Throws InputError for a size
  // mismatch, no points, non-finite values or invalid options.
  CloudSurface(Eigen::MatrixX3d P, Eigen::MatrixX3d N, CloudSurfaceOptions options = {});
  ~CloudSurface() override;
  CloudSurface(const CloudSurface&) = delete;
  CloudSurface& operator=(const CloudSurface&) = delete;

  int num_elements() const override { return static_cast<int>(P_.rows()); }
  // A uniform random point index.
  CloudPoint RandomLocation(Rng& rng) const override;
  void Candidates(const CloudPoint& from, double step, Rng& rng,
                  std::vector<CloudPoint>* out) const override;
  // The point's position and estimated outward normal. Throws InputError for an index out of
  // range.
  Contact ContactAt(const CloudPoint& location) const override;

  const Eigen::MatrixX3d& points() const { return P_; }
  const Eigen::MatrixX3d& normals() const { return N_; }
  double diagonal() const { return diagonal_; }

 private:
  struct Index;
  Eigen::MatrixX3d P_;
  Eigen::MatrixX3d N_;
  CloudSurfaceOptions options_;
  double diagonal_ = 0.0;
  std::unique_ptr<Index> index_;
};

// The torque convention for a cloud without a mesh: c the centroid of the points, rho the
// largest distance from it to a point (the mesh convention with vertices replaced by points).
GraspModel CloudGraspModel(const Eigen::MatrixX3d& P, double mu, int cone_edges);

}  // namespace trigrasp::cloud

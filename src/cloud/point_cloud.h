#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/random.h"

namespace trigrasp::cloud {

// Reads the x, y, z fields of a PCD or PLY file (by extension, case-insensitive) through PCL's IO.
// Returns #P by 3 positions. Throws InputError with the text "PATH: reason" for a missing or
// unreadable file, an unknown extension, a cloud with no points, or a cloud with non-finite
// (NaN or infinite) points, saying how many.
Eigen::MatrixX3d LoadPointCloud(const std::string& path);

// Writes P (#P by 3) and, when not empty, unit normals N (#P by 3) as binary PCD or PLY (by
// extension), atomically (a temporary name, then a rename). Throws InputError for another
// extension, a size mismatch or when the file cannot be written.
void WritePointCloud(const std::string& path, const Eigen::MatrixX3d& P,
                     const Eigen::MatrixX3d& N = Eigen::MatrixX3d());

// A cloud drawn from a mesh, with what it was drawn from.
struct SampledCloud {
  Eigen::MatrixX3d points;           // #P by 3, with noise
  Eigen::MatrixX3d true_normals;     // #P by 3 outward unit face normals at the noise-free points
  std::vector<SurfacePoint> source;  // #P noise-free mesh points
};

// How a cloud is drawn from a mesh: `points` points uniformly over the surface
// (SampleSurfacePoint), each moved by isotropic Gaussian noise of standard deviation
// noise * (bounding-box diagonal of the mesh) per coordinate.
struct CloudSampling {
  int points = 10000;
  double noise = 0.0;

  static constexpr double kMaxNoise = 10.0;

  // False, with the reason naming the field ("points must be at least 1, got 0"), unless
  // points >= 1 and noise is in [0, kMaxNoise].
  bool IsValid(std::string* error) const;
};

// A cloud drawn from the mesh as `sampling` says. Throws InputError for an invalid `sampling`.
SampledCloud SampleCloud(const TriangleMesh& mesh, const CloudSampling& sampling, Rng& rng);

// The length of the diagonal of P's axis-aligned bounding box.
double BoundingBoxDiagonal(const Eigen::MatrixX3d& P);

}  // namespace trigrasp::cloud

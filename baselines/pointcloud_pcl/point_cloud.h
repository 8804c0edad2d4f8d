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

// `count` points drawn uniformly over the surface (SampleSurfacePoint), each moved by isotropic
// Gaussian noise of standard deviation noise * (bounding-box diagonal of the mesh) per coordinate.
// Throws InputError unless count >= 1 and noise is finite and >= 0.
SampledCloud SampleCloud(const TriangleMesh& mesh, int count, double noise, Rng& rng);

// The length of the diagonal of P's axis-aligned bounding box.
double BoundingBoxDiagonal(const Eigen::MatrixX3d& P);

// The shortest decimal text that reads back as x ("0.01", "1e-05", "nan"), for error messages.
std::string FormatNumber(double x);

}  // namespace trigrasp::cloud

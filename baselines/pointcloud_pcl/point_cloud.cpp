#include "pointcloud_pcl/point_cloud.h"

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "trigrasp/error.h"
#include "trigrasp/mesh/sample_surface.h"

namespace trigrasp::cloud {
namespace {

enum class Format { kPcd, kPly };

Format FormatOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pcd") return Format::kPcd;
  if (ext == ".ply") return Format::kPly;
  throw InputError(path + ": unknown point-cloud extension '" + ext + "' (expected .pcd or .ply)");
}

// PCL reports through its console by default; the project reports through exceptions.
void SilencePcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

}  // namespace

Eigen::MatrixX3d LoadPointCloud(const std::string& path) {
  const Format format = FormatOf(path);
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path + ": cannot open file");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw InputError(path + ": empty file");
  }
  SilencePcl();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const int status = format == Format::kPcd ? pcl::io::loadPCDFile(path, cloud)
                                            : pcl::io::loadPLYFile(path, cloud);
  if (status < 0) {
    throw InputError(path + ": cannot read the point cloud (PCL's " +
                     std::string(format == Format::kPcd ? "PCD" : "PLY") +
                     " reader failed with status " + std::to_string(status) + ")");
  }
  if (cloud.empty()) throw InputError(path + ": no points");
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(cloud.size()), 3);
  long non_finite = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& q = cloud[i];
    P.row(static_cast<Eigen::Index>(i)) << q.x, q.y, q.z;
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) ++non_finite;
  }
  if (non_finite > 0) {
    throw InputError(path + ": " + std::to_string(non_finite) + " of " +
                     std::to_string(cloud.size()) +
                     " points are not finite (NaN or infinite); remove them first");
  }
  return P;
}

void WritePointCloud(const std::string& path, const Eigen::MatrixX3d& P,
                     const Eigen::MatrixX3d& N) {
  const Format format = FormatOf(path);
  if (N.size() != 0 && N.rows() != P.rows()) {
    throw InputError(path + ": " + std::to_string(N.rows()) + " normals for " +
                     std::to_string(P.rows()) + " points");
  }
  SilencePcl();
  const std::string tmp = path + ".tmp";
  int status = 0;
  if (N.size() == 0) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.resize(static_cast<std::size_t>(P.rows()));
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      cloud[static_cast<std::size_t>(i)].getVector3fMap() = P.row(i).transpose().cast<float>();
    }
    status = format == Format::kPcd ? pcl::io::savePCDFileBinary(tmp, cloud)
                                    : pcl::io::savePLYFileBinary(tmp, cloud);
  } else {
    pcl::PointCloud<pcl::PointNormal> cloud;
    cloud.resize(static_cast<std::size_t>(P.rows()));
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      auto& q = cloud[static_cast<std::size_t>(i)];
      q.getVector3fMap() = P.row(i).transpose().cast<float>();
      q.getNormalVector3fMap() = N.row(i).transpose().cast<float>();
    }
    status = format == Format::kPcd ? pcl::io::savePCDFileBinary(tmp, cloud)
                                    : pcl::io::savePLYFileBinary(tmp, cloud);
  }
  if (status < 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write the point cloud");
  }
}

SampledCloud SampleCloud(const TriangleMesh& mesh, int count, double noise, Rng& rng) {
  if (count < 1) throw InputError("--points: expected at least 1, got " + std::to_string(count));
  if (!std::isfinite(noise) || noise < 0.0) {
    throw InputError("--noise: expected a finite number >= 0, got " + std::to_string(noise));
  }
  const double sigma = noise * (mesh.bbox_max() - mesh.bbox_min()).norm();
  SampledCloud out;
  out.points.resize(count, 3);
  out.true_normals.resize(count, 3);
  out.source.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const SurfacePoint s = SampleSurfacePoint(mesh, rng);
    Eigen::Vector3d p = s.Position(mesh);
    if (sigma > 0.0) {
      // Drawn in a fixed order (x, y, z) so that a seed gives the same cloud everywhere.
      const double dx = StandardNormal(rng);
      const double dy = StandardNormal(rng);
      const double dz = StandardNormal(rng);
      p += sigma * Eigen::Vector3d(dx, dy, dz);
    }
    out.points.row(i) = p.transpose();
    out.true_normals.row(i) = mesh.face_normals().row(s.face);
    out.source.push_back(s);
  }
  return out;
}

double BoundingBoxDiagonal(const Eigen::MatrixX3d& P) {
  if (P.rows() == 0) return 0.0;
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
}

}  // namespace trigrasp::cloud

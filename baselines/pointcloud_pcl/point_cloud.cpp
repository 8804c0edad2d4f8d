#include "pointcloud_pcl/point_cloud.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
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

// PCL's PCD reader can crash on a file without a PCD header, so the header is checked first:
// FIELDS naming x, y and z, and DATA, before the first data line. Returns what is missing, or "".
std::string PcdHeaderProblem(std::ifstream& in) {
  bool fields = false;
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    if (key == "FIELDS") {
      std::string f;
      int xyz = 0;
      while (words >> f) xyz |= f == "x" ? 1 : f == "y" ? 2 : f == "z" ? 4 : 0;
      if (xyz != 7) return "its FIELDS line does not name x, y and z";
      fields = true;
    } else if (key == "DATA") {
      return fields ? "" : "no FIELDS line before DATA";
    } else if (key != "VERSION" && key != "SIZE" && key != "TYPE" && key != "COUNT" &&
               key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT" && key != "POINTS") {
      return "not a PCD header line: '" + line.substr(0, 40) + "'";
    }
  }
  return "no DATA line in the header";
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
    if (format == Format::kPcd) {
      const std::string problem = PcdHeaderProblem(probe);
      if (!problem.empty()) {
        throw InputError(path + ": cannot read the point cloud (not a PCD file: " + problem + ")");
      }
    }
  }
  SilencePcl();
  // Read the untyped blob first: PCL's conversion to typed points indexes data[0] even when
  // the cloud is empty (undefined behaviour), so an empty cloud is refused before converting.
  pcl::PCLPointCloud2 blob;
  const int status =
      format == Format::kPcd ? pcl::io::loadPCDFile(path, blob) : pcl::io::loadPLYFile(path, blob);
  if (status < 0) {
    throw InputError(path + ": cannot read the point cloud (PCL's " +
                     std::string(format == Format::kPcd ? "PCD" : "PLY") +
                     " reader failed with status " + std::to_string(status) + ")");
  }
  if (static_cast<std::size_t>(blob.width) * blob.height == 0 || blob.data.empty()) {
    throw InputError(path + ": no points");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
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
  ReplaceFileAtomically(path, [&](const std::string& temporary) {
    int status = 0;
    if (N.size() == 0) {
      pcl::PointCloud<pcl::PointXYZ> cloud;
      cloud.resize(static_cast<std::size_t>(P.rows()));
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        cloud[static_cast<std::size_t>(i)].getVector3fMap() = P.row(i).transpose().cast<float>();
      }
      status = format == Format::kPcd ? pcl::io::savePCDFileBinary(temporary, cloud)
                                      : pcl::io::savePLYFileBinary(temporary, cloud);
    } else {
      pcl::PointCloud<pcl::PointNormal> cloud;
      cloud.resize(static_cast<std::size_t>(P.rows()));
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        auto& q = cloud[static_cast<std::size_t>(i)];
        q.getVector3fMap() = P.row(i).transpose().cast<float>();
        q.getNormalVector3fMap() = N.row(i).transpose().cast<float>();
      }
      status = format == Format::kPcd ? pcl::io::savePCDFileBinary(temporary, cloud)
                                      : pcl::io::savePLYFileBinary(temporary, cloud);
    }
    if (status < 0) throw InputError(path + ": cannot write the point cloud");
  });
}

bool CloudSampling::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (points < 1) return fail("points must be at least 1, got " + std::to_string(points));
  // Beyond ten times the object's size the cloud is no longer of the object (and coordinates
  // of 1e40 once reached an assertion inside PCL).
  if (!std::isfinite(noise) || noise < 0.0 || noise > kMaxNoise) {
    return fail("noise must be in [0, " + std::to_string(static_cast<int>(kMaxNoise)) +
                "] (times the bounding-box diagonal), got " + FormatShortest(noise));
  }
  return true;
}

SampledCloud SampleCloud(const TriangleMesh& mesh, const CloudSampling& sampling, Rng& rng) {
  std::string error;
  if (!sampling.IsValid(&error)) throw InputError(error);
  const int count = sampling.points;
  const double sigma = sampling.noise * (mesh.bbox_max() - mesh.bbox_min()).norm();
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

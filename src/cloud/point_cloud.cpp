#include "cloud/point_cloud.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/internal/ply_check.h"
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

// PCL's PCD reader can crash on a file without a PCD header, index past the ends of its
// SIZE/TYPE/COUNT lists when they are shorter than FIELDS, and allocates what POINTS says, so the
// header is checked first: FIELDS naming x, y and z; SIZE (1, 2, 4 or 8), TYPE (I, U or F) and
// COUNT (1 or more) with one entry a field; POINTS (or WIDTH x HEIGHT) within what the
// file's bytes can hold; and DATA. Returns what is wrong, or "".
std::string PcdHeaderProblem(std::ifstream& in, std::uintmax_t file_bytes) {
  std::vector<std::string> fields, sizes, types, counts;
  unsigned long long width = 1, height = 1, points = 0;
  bool has_points = false;
  const auto number = [](const std::string& text, unsigned long long* x) {
    if (text.empty() || text.size() > 18 ||
        text.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *x = std::stoull(text);
    return true;
  };
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    std::vector<std::string> values;
    for (std::string w; words >> w;) values.push_back(w);
    if (key == "FIELDS") {
      fields = values;
      int xyz = 0;
      for (const std::string& f : fields) xyz |= f == "x" ? 1 : f == "y" ? 2 : f == "z" ? 4 : 0;
      if (xyz != 7) return "its FIELDS line does not name x, y and z";
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      (key == "SIZE" ? sizes : key == "TYPE" ? types : counts) = values;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      unsigned long long x = 0;
      if (values.size() != 1 || !number(values[0], &x))
        return key + " is not a whole number: '" + line.substr(0, 40) + "'";
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = x;
      has_points |= key == "POINTS";
    } else if (key == "DATA") {
      if (fields.empty()) return "no FIELDS line before DATA";
      if (sizes.size() != fields.size() || types.size() != fields.size() ||
          (!counts.empty() && counts.size() != fields.size()))
        return "SIZE, TYPE and COUNT need one entry for each of the " +
               std::to_string(fields.size()) + " FIELDS";
      unsigned long long point_bytes = 0, point_values = 0;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        unsigned long long size = 0, count = 1;
        if (!number(sizes[i], &size) || (size != 1 && size != 2 && size != 4 && size != 8))
          return "SIZE '" + sizes[i] + "' is not 1, 2, 4 or 8";
        if (types[i] != "I" && types[i] != "U" && types[i] != "F")
          return "TYPE '" + types[i] + "' is not I, U or F";
        if (!counts.empty() && (!number(counts[i], &count) || count < 1 || count > 1000000))
          return "COUNT '" + counts[i] + "' is not in 1..1000000";
        point_bytes += size * count;
        point_values += count;
      }
      if (!has_points) points = width * height;
      if (width > (1ull << 40) || height > (1ull << 40) || points != width * height)
        return "POINTS is not WIDTH x HEIGHT";
      const std::string data = values.empty() ? "" : values[0];
      if (data != "ascii" && data != "binary" && data != "binary_compressed")
        return "DATA is not ascii, binary or binary_compressed";
      // ASCII needs at least 2 bytes a value, binary point_bytes a point; compressed data is
      // held to 1 GB unpacked.
      const double need = data == "ascii"    ? 2.0 * static_cast<double>(points) * point_values
                          : data == "binary" ? static_cast<double>(points) * point_bytes
                                             : 0.0;
      if (need > static_cast<double>(file_bytes) || static_cast<double>(points) * point_bytes > 1e9)
        return "its header promises " + std::to_string(points) + " points, more than the file " +
               "holds";
      return "";
    } else if (key != "VERSION" && key != "VIEWPOINT") {
      return "not a PCD header line: '" + line.substr(0, 40) + "'";
    }
  }
  return "no DATA line in the header";
}

// One value of a cloud's field, stored as PCL's `datatype` at `at`, as a double.
double FieldValue(const std::uint8_t* at, std::uint8_t datatype) {
  const auto read = [at](auto x) {
    std::memcpy(&x, at, sizeof x);
    return static_cast<double>(x);
  };
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return read(std::int8_t{});
    case pcl::PCLPointField::UINT8:
      return read(std::uint8_t{});
    case pcl::PCLPointField::INT16:
      return read(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return read(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return read(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return read(std::uint32_t{});
    case pcl::PCLPointField::INT64:
      return read(std::int64_t{});
    case pcl::PCLPointField::UINT64:
      return read(std::uint64_t{});
    case pcl::PCLPointField::FLOAT64:
      return read(double{});
    default:
      return read(float{});
  }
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
      const std::string problem = PcdHeaderProblem(probe, std::filesystem::file_size(path));
      if (!problem.empty()) {
        throw InputError(path + ": cannot read the point cloud (not a PCD file: " + problem + ")");
      }
    } else {
      // PCL's PLY reader takes a negative count for a huge one and allocates it: the mesh
      // loader's PLY check (the header, every count against the bytes, x, y, z) comes first.
      std::ostringstream bytes;
      bytes << probe.rdbuf();
      const std::string problem = internal::PlyProblem(bytes.str());
      if (!problem.empty()) {
        throw InputError(path + ": cannot read the point cloud (" + problem + ")");
      }
    }
  }
  SilencePcl();
  // Read the untyped blob first: PCL's conversion to typed points indexes data[0] even when
  // the cloud is empty (undefined behaviour), so an empty cloud is refused before converting.
  pcl::PCLPointCloud2 blob;
  int status = 0;
  try {
    status = format == Format::kPcd ? pcl::io::loadPCDFile(path, blob)
                                    : pcl::io::loadPLYFile(path, blob);
  } catch (const std::exception& e) {
    // PCL's readers throw on some malformed files (an index past a list's end, a bad number).
    throw InputError(path + ": cannot read the point cloud (" + e.what() + ")");
  }
  if (status < 0) {
    throw InputError(path + ": cannot read the point cloud (PCL's " +
                     std::string(format == Format::kPcd ? "PCD" : "PLY") +
                     " reader failed with status " + std::to_string(status) + ")");
  }
  if (static_cast<std::size_t>(blob.width) * blob.height == 0 || blob.data.empty()) {
    throw InputError(path + ": no points");
  }
  // x, y and z are read from the blob in the type the file stores them in: PCL's conversion to
  // typed points copies only the fields whose type is the point's float, and leaves a double
  // (Open3D's PLY, a PCD of TYPE F SIZE 8) at zero.
  const std::size_t count = static_cast<std::size_t>(blob.width) * blob.height;
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(count), 3);
  for (int k = 0; k < 3; ++k) {
    const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
    const auto field = std::find_if(blob.fields.begin(), blob.fields.end(),
                                    [&](const pcl::PCLPointField& f) { return f.name == name; });
    if (field == blob.fields.end()) throw InputError(path + ": no " + name + " field");
    const std::size_t size = pcl::getFieldSize(field->datatype);
    if (size == 0 || field->offset + size > blob.point_step ||
        static_cast<std::size_t>(blob.point_step) * count > blob.data.size()) {
      throw InputError(path + ": cannot read the point cloud (its " + name +
                       " field is malformed)");
    }
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint8_t* at = blob.data.data() + i * blob.point_step + field->offset;
      P(static_cast<Eigen::Index>(i), k) = FieldValue(at, field->datatype);
    }
  }
  long non_finite = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) non_finite += !P.row(i).allFinite();
  if (non_finite > 0) {
    throw InputError(path + ": " + std::to_string(non_finite) + " of " + std::to_string(count) +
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

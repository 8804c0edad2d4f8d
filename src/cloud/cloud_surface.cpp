#include "cloud/cloud_surface.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cloud/point_cloud.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/grasp/friction_cone.h"

namespace trigrasp::cloud {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Eqs. 5-10 move along six directions; in an equilateral triangle they are 60 degrees apart.
constexpr int kDirections = 6;

}  // namespace

// The kd-tree stays behind the header: PCL types do not leak into the public interface. Radius
// searches copy their parameters, so concurrent searches from several restarts are safe.
struct CloudSurface::Index {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree{/*sorted=*/false};
};

bool CloudSurfaceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!std::isfinite(step_radius) || step_radius <= 0.0) {
    return fail("step_radius must be finite and > 0, got " + FormatShortest(step_radius));
  }
  if (!std::isfinite(max_normal_turn_deg) || max_normal_turn_deg <= 0.0 ||
      max_normal_turn_deg > 180.0) {
    return fail("max_normal_turn_deg must be in (0, 180], got " +
                FormatShortest(max_normal_turn_deg));
  }
  return true;
}

CloudSurface::CloudSurface(Eigen::MatrixX3d P, Eigen::MatrixX3d N, CloudSurfaceOptions options)
    : P_(std::move(P)), N_(std::move(N)), options_(options), index_(new Index) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
  if (P_.rows() == 0) throw InputError("no points");
  if (N_.rows() != P_.rows()) {
    throw InputError(std::to_string(N_.rows()) + " normals for " + std::to_string(P_.rows()) +
                     " points");
  }
  if (!P_.allFinite() || !N_.allFinite()) throw InputError("non-finite point or normal");
  for (Eigen::Index i = 0; i < N_.rows(); ++i) {
    if (std::abs(N_.row(i).norm() - 1.0) > 1e-6) {
      throw InputError("normal " + std::to_string(i) + " is not a unit vector");
    }
  }
  diagonal_ = BoundingBoxDiagonal(P_);
  index_->cloud->resize(static_cast<std::size_t>(P_.rows()));
  for (Eigen::Index i = 0; i < P_.rows(); ++i) {
    (*index_->cloud)[static_cast<std::size_t>(i)].getVector3fMap() =
        P_.row(i).transpose().cast<float>();
  }
  index_->tree.setInputCloud(index_->cloud);
}

CloudSurface::~CloudSurface() = default;

CloudPoint CloudSurface::RandomLocation(Rng& rng) const {
  return CloudPoint{UniformInt(rng, num_elements())};
}

void CloudSurface::Candidates(const CloudPoint& from, double step, Rng& /*rng*/,
                              std::vector<CloudPoint>* out) const {
  out->clear();
  const int i = from.index;
  if (i < 0 || i >= num_elements()) {
    throw InputError("cloud point " + std::to_string(i) + " out of range [0, " +
                     std::to_string(num_elements()) + ")");
  }
  const double r = step * options_.step_radius * diagonal_;
  if (!(r > 0.0)) return;
  std::vector<int> ids;
  std::vector<float> d2;
  index_->tree.radiusSearch((*index_->cloud)[static_cast<std::size_t>(i)], r, ids, d2);

  const Eigen::Vector3d p = P_.row(i).transpose();
  const Eigen::Vector3d n = N_.row(i).transpose();
  const double min_cos = std::cos(options_.max_normal_turn_deg * kPi / 180.0);
  // Sorted so that ties between equally near neighbours go to the lower index on every run.
  std::sort(ids.begin(), ids.end());
  ids.erase(std::remove_if(ids.begin(), ids.end(),
                           [&](int j) { return j == i || N_.row(j).dot(n) < min_cos; }),
            ids.end());
  if (ids.empty()) return;

  Eigen::Vector3d t1, t2;
  TangentFrame(n, &t1, &t2);
  for (int k = 0; k < kDirections; ++k) {
    const double theta = 2.0 * kPi * k / kDirections;
    const Eigen::Vector3d u = std::cos(theta) * t1 + std::sin(theta) * t2;
    const Eigen::Vector3d target = p + r * u;
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int j : ids) {
      const Eigen::Vector3d q = P_.row(j).transpose();
      if ((q - p).dot(u) <= 0.0) continue;
      const double dist2 = (q - target).squaredNorm();
      if (dist2 < best_d2) {
        best_d2 = dist2;
        best = j;
      }
    }
    if (best < 0) continue;
    const bool seen =
        std::any_of(out->begin(), out->end(), [&](const CloudPoint& s) { return s.index == best; });
    if (seen) continue;
    out->push_back(CloudPoint{best});
  }
}

Contact CloudSurface::ContactAt(const CloudPoint& location) const {
  const int i = location.index;
  if (i < 0 || i >= num_elements()) {
    throw InputError("cloud point " + std::to_string(i) + " out of range [0, " +
                     std::to_string(num_elements()) + ")");
  }
  Contact c;
  c.p = P_.row(i).transpose();
  c.n_out = N_.row(i).transpose();
  return c;
}

GraspModel CloudGraspModel(const Eigen::MatrixX3d& P, double mu, int cone_edges) {
  if (P.rows() == 0) throw InputError("no points");
  GraspModel model;
  model.mu = mu;
  model.cone_edges = cone_edges;
  model.torque_origin = P.colwise().mean().transpose();
  model.torque_scale = (P.rowwise() - model.torque_origin.transpose()).rowwise().norm().maxCoeff();
  if (!(model.torque_scale > 0.0)) model.torque_scale = 1.0;  // a single point or all coincide
  return model;
}

}  // namespace trigrasp::cloud

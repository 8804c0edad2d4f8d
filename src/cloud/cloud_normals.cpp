#include "cloud/cloud_normals.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/search.h>
#include <flann/flann.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <queue>
#include <tuple>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::cloud {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A fitted plane needs three points.
constexpr int kMinPlanePoints = 3;

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const Eigen::MatrixX3d& P) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    (*cloud)[static_cast<std::size_t>(i)].getVector3fMap() = P.row(i).transpose().cast<float>();
  }
  return cloud;
}

// The k-d tree of PCL's KdTreeFLANN (FLANN's single k-d tree of the points as floats, 15 points
// a leaf, searched exactly), asked for the nearest points of all points in one search. PCL asks
// FLANN one point at a time, and each of FLANN's searches opens an OpenMP parallel region whose
// end wakes its team through a system call, which costs more than the search itself; the
// answers, each point's from the same tree by the same search, are the same.
class CloudIndex {
 public:
  explicit CloudIndex(const Eigen::MatrixX3d& P)
      : rows_(static_cast<std::size_t>(P.rows())),
        xyz_(Floats(P)),
        index_(flann::Matrix<float>(xyz_.data(), rows_, 3), flann::KDTreeSingleIndexParams(15)) {
    index_.buildIndex();
  }

  // Row i (of k) of *ids and *d2: the k points nearest to point i, nearest first (itself among
  // them), and their squared distances, as KdTreeFLANN::nearestKSearch gives them.
  void Nearest(int k, std::vector<std::size_t>* ids, std::vector<float>* d2) const {
    const std::size_t columns = static_cast<std::size_t>(k);
    ids->resize(rows_ * columns);
    d2->resize(rows_ * columns);
    flann::Matrix<std::size_t> id_matrix(ids->data(), rows_, columns);
    flann::Matrix<float> d2_matrix(d2->data(), rows_, columns);
    index_.knnSearch(flann::Matrix<float>(const_cast<float*>(xyz_.data()), rows_, 3), id_matrix,
                     d2_matrix, columns, flann::SearchParams(-1, 0.0f));
  }

 private:
  static std::vector<float> Floats(const Eigen::MatrixX3d& P) {
    std::vector<float> xyz(static_cast<std::size_t>(P.rows()) * 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      for (int c = 0; c < 3; ++c)
        xyz[static_cast<std::size_t>(3 * i + c)] = static_cast<float>(P(i, c));
    }
    return xyz;
  }

  std::size_t rows_;
  std::vector<float> xyz_;
  flann::KDTreeSingleIndex<flann::L2_Simple<float>> index_;
};

// Hands PCL's NormalEstimation the neighbours found beforehand (CloudIndex::Nearest): it asks for
// the k nearest points of each point of its own cloud, by index, and nothing else.
class FoundNeighbours final : public pcl::search::Search<pcl::PointXYZ> {
 public:
  FoundNeighbours(const std::vector<std::size_t>& ids, const std::vector<float>& d2, int k)
      : pcl::search::Search<pcl::PointXYZ>("found neighbours", true), ids_(ids), d2_(d2), k_(k) {}

  using pcl::search::Search<pcl::PointXYZ>::nearestKSearch;

  int nearestKSearch(const pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::index_t index, int k,
                     pcl::Indices& k_indices, std::vector<float>& k_sqr_distances) const override {
    TRIGRASP_CHECK(k == k_ && &cloud == input_.get() && index >= 0 &&
                       static_cast<std::size_t>(index) * k_ < ids_.size(),
                   "NormalEstimation asks for the neighbours that were found");
    const std::size_t from = static_cast<std::size_t>(index) * static_cast<std::size_t>(k_);
    k_indices.resize(static_cast<std::size_t>(k_));
    k_sqr_distances.resize(static_cast<std::size_t>(k_));
    for (std::size_t c = 0; c < static_cast<std::size_t>(k_); ++c) {
      k_indices[c] = static_cast<pcl::index_t>(ids_[from + c]);
      k_sqr_distances[c] = d2_[from + c];
    }
    return k_;
  }
  int nearestKSearch(const pcl::PointXYZ& /*point*/, int /*k*/, pcl::Indices& /*k_indices*/,
                     std::vector<float>& /*k_sqr_distances*/) const override {
    TRIGRASP_CHECK(false, "NormalEstimation asks for neighbours by index");
    return 0;
  }
  int radiusSearch(const pcl::PointXYZ& /*point*/, double /*radius*/, pcl::Indices& /*k_indices*/,
                   std::vector<float>& /*k_sqr_distances*/,
                   unsigned int /*max_nn*/) const override {
    TRIGRASP_CHECK(false, "NormalEstimation with k asks for no radius");
    return 0;
  }

 private:
  const std::vector<std::size_t>& ids_;
  const std::vector<float>& d2_;
  int k_;
};

// OrientNormalsOutward with the index of P.
void OrientWithIndex(const Eigen::MatrixX3d& P, int orient_k, const CloudIndex& index,
                     Eigen::MatrixX3d* N);

}  // namespace

bool NormalOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!std::isfinite(radius) || radius < 0.0) {
    return fail("radius must be finite and >= 0 (0: the k nearest points), got " +
                FormatShortest(radius));
  }
  if (radius == 0.0 && k < kMinPlanePoints) {
    return fail("k must be at least 3 (a plane through the neighbours), got " + std::to_string(k));
  }
  if (orient_k < 1) return fail("orient_k must be at least 1, got " + std::to_string(orient_k));
  return true;
}

Eigen::MatrixX3d EstimateNormals(const Eigen::MatrixX3d& P, const NormalOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  const long n = static_cast<long>(P.rows());
  if (n == 0) throw InputError("no points");
  if (options.radius == 0.0 && n < options.k) {
    throw InputError(std::to_string(n) + " points, fewer than the " + std::to_string(options.k) +
                     " neighbours a normal is fitted to (k " + std::to_string(options.k) + ")");
  }
  if (n < kMinPlanePoints) {
    throw InputError(std::to_string(n) + " points, fewer than the 3 a normal is fitted to");
  }
  auto cloud = ToPcl(P);
  const CloudIndex index(P);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(cloud);
  std::vector<std::size_t> ids;
  std::vector<float> d2;
  if (options.radius > 0.0) {
    estimation.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    estimation.setRadiusSearch(options.radius);
  } else {
    index.Nearest(options.k, &ids, &d2);
    estimation.setSearchMethod(std::make_shared<FoundNeighbours>(ids, d2, options.k));
    estimation.setKSearch(options.k);
  }
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);

  Eigen::MatrixX3d N(n, 3);
  long missing = 0;
  for (long i = 0; i < n; ++i) {
    const auto& m = normals[static_cast<std::size_t>(i)];
    Eigen::Vector3d v(m.normal_x, m.normal_y, m.normal_z);
    if (!v.allFinite() || v.norm() < 0.5) {
      ++missing;
      v = Eigen::Vector3d::UnitZ();
    }
    N.row(i) = v.normalized().transpose();
  }
  if (missing > 0 && options.radius > 0.0) {
    throw InputError(std::to_string(missing) + " of " + std::to_string(n) +
                     " points have fewer than 3 neighbours within radius " +
                     FormatShortest(options.radius) + " (choose a larger radius)");
  }
  if (missing > 0) {
    // k neighbours always exist; no plane through them means they coincide or lie on a line.
    throw InputError(std::to_string(missing) + " of " + std::to_string(n) +
                     " points have no normal: their " + std::to_string(options.k) +
                     " nearest neighbours coincide or lie on a line (choose a larger k)");
  }
  OrientWithIndex(P, options.orient_k, index, &N);
  return N;
}

void OrientNormalsOutward(const Eigen::MatrixX3d& P, int orient_k, Eigen::MatrixX3d* N) {
  if (N->rows() != P.rows()) {
    throw InputError(std::to_string(N->rows()) + " normals for " + std::to_string(P.rows()) +
                     " points");
  }
  if (P.rows() == 0) return;
  OrientWithIndex(P, orient_k, CloudIndex(P), N);
}

namespace {

void OrientWithIndex(const Eigen::MatrixX3d& P, int orient_k, const CloudIndex& index,
                     Eigen::MatrixX3d* N) {
  const int n = static_cast<int>(P.rows());
  const int k = std::min(orient_k, n - 1);

  // The symmetric k-nearest-neighbour graph.
  std::vector<std::vector<int>> adjacency(static_cast<std::size_t>(n));
  if (k > 0) {
    std::vector<std::size_t> ids;
    std::vector<float> d2;
    index.Nearest(k + 1, &ids, &d2);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c <= k; ++c) {
        const int j = static_cast<int>(ids[static_cast<std::size_t>(i) * (k + 1) + c]);
        if (j == i) continue;
        adjacency[static_cast<std::size_t>(i)].push_back(j);
        adjacency[static_cast<std::size_t>(j)].push_back(i);
      }
    }
    for (auto& a : adjacency) {
      std::sort(a.begin(), a.end());
      a.erase(std::unique(a.begin(), a.end()), a.end());
    }
  }
  // a_ij = n_i^T (I - d d^T) n_j, d = unit(p_j - p_i): the normals' agreement once their
  // components along the segment are removed, i.e. after unfolding the surface about the line
  // perpendicular to d. On a smooth patch it is n_i . n_j; across a sharp edge, where the two
  // normals are orthogonal and n_i . n_j carries no sign, it is still about 1/2 with the right
  // signs and -1/2 with one flipped (both a convex and a concave edge); across a thin gap
  // (d along the normals) it is near 0 and says nothing.
  auto agreement = [&](int i, int j) {
    const Eigen::Vector3d ni = N->row(i).transpose();
    const Eigen::Vector3d nj = N->row(j).transpose();
    Eigen::Vector3d d = (P.row(j) - P.row(i)).transpose();
    const double len = d.norm();
    if (len > 0.0) d /= len;
    return ni.dot(nj) - ni.dot(d) * nj.dot(d);
  };
  auto weight = [&](int i, int j) {
    const Eigen::Vector3d ni = N->row(i).transpose();
    const Eigen::Vector3d nj = N->row(j).transpose();
    Eigen::Vector3d d = (P.row(j) - P.row(i)).transpose();
    const double len = d.norm();
    const double off_plane =
        len > 0.0 ? (std::abs(d.dot(ni)) + std::abs(d.dot(nj))) / (2 * len) : 0.0;
    return 1.0 - std::abs(agreement(i, j)) + off_plane;
  };

  // Prim's algorithm from the highest point of each component; a vertex joins the tree with the
  // sign that agrees with its parent (a_ij >= 0). Ties break on indices, so the result is
  // deterministic.
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return P(a, 2) > P(b, 2); });
  std::vector<char> in_tree(static_cast<std::size_t>(n), 0);
  using Item = std::tuple<double, int, int>;  // weight, vertex, parent
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int seed : order) {
    if (in_tree[static_cast<std::size_t>(seed)]) continue;
    if ((*N)(seed, 2) < 0.0) N->row(seed) *= -1.0;
    queue.emplace(0.0, seed, -1);
    while (!queue.empty()) {
      const auto [w, v, parent] = queue.top();
      queue.pop();
      (void)w;
      if (in_tree[static_cast<std::size_t>(v)]) continue;
      in_tree[static_cast<std::size_t>(v)] = 1;
      if (parent >= 0 && agreement(parent, v) < 0.0) N->row(v) *= -1.0;
      for (int u : adjacency[static_cast<std::size_t>(v)]) {
        if (!in_tree[static_cast<std::size_t>(u)]) queue.emplace(weight(v, u), u, v);
      }
    }
  }
}

}  // namespace

NormalError CompareNormals(const Eigen::MatrixX3d& estimated, const Eigen::MatrixX3d& truth) {
  if (estimated.rows() != truth.rows()) {
    throw InputError(std::to_string(estimated.rows()) + " estimated normals for " +
                     std::to_string(truth.rows()) + " true ones");
  }
  NormalError e;
  const long n = static_cast<long>(truth.rows());
  if (n == 0) return e;
  long flipped = 0;
  double sum = 0.0;
  for (long i = 0; i < n; ++i) {
    const double c =
        std::clamp(estimated.row(i).normalized().dot(truth.row(i).normalized()), -1.0, 1.0);
    const double deg = std::acos(c) * 180.0 / kPi;
    sum += deg;
    e.max_deg = std::max(e.max_deg, deg);
    if (c < 0.0) ++flipped;
  }
  e.mean_deg = sum / static_cast<double>(n);
  e.flipped_fraction = static_cast<double>(flipped) / static_cast<double>(n);
  return e;
}

}  // namespace trigrasp::cloud

#include "trigrasp/mesh/sample_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace trigrasp {
namespace {

// Two triangles of areas 0.5 and 1.5 (a 1 x 1 right triangle and a 1 x 3 one).
TriangleMesh TwoTriangles() {
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0,  //
      5, 0, 0, 6, 0, 0, 5, 3, 0;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  return TriangleMesh(V, F);
}

TEST(SampleSurfacePoint, FacesAreDrawnInProportionToArea) {
  const TriangleMesh mesh = TwoTriangles();
  ASSERT_NEAR(mesh.face_areas()(0), 0.5, 1e-15);
  ASSERT_NEAR(mesh.face_areas()(1), 1.5, 1e-15);
  Rng rng(2024);
  const int n = 40000;
  int in_first = 0;
  for (int i = 0; i < n; ++i) {
    const SurfacePoint p = SampleSurfacePoint(mesh, rng);
    p.Validate(mesh);
    in_first += p.face == 0;
  }
  // Binomial(n, 1/4): 6 standard deviations.
  const double mean = n * 0.25, sigma = std::sqrt(n * 0.25 * 0.75);
  EXPECT_LT(std::abs(in_first - mean), 6 * sigma) << in_first;
}

TEST(SamplePointInFace, IsUniformInsideTheTriangle) {
  const TriangleMesh mesh = TwoTriangles();
  Rng rng(99);
  // Split the reference triangle into 4 congruent sub-triangles by its midpoints; each must get a
  // quarter of the points. Chi-square with 3 degrees of freedom: P(X > 40) < 1e-8.
  const int n = 40000;
  std::vector<int> counts(4, 0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const SurfacePoint p = SamplePointInFace(mesh, 1, rng);
    ASSERT_EQ(p.face, 1);
    ASSERT_GE(p.alpha1, 0.0);
    ASSERT_GE(p.alpha2, 0.0);
    ASSERT_LE(p.alpha1 + p.alpha2, 1.0);
    const int cell = p.alpha1 >= 0.5 ? 1 : p.alpha2 >= 0.5 ? 2 : p.alpha1 + p.alpha2 <= 0.5 ? 0 : 3;
    ++counts[cell];
    mean += p.Position(mesh);
  }
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - n / 4.0) * (c - n / 4.0) / (n / 4.0);
  EXPECT_LT(chi2, 40.0);
  // The mean point is the centroid (5.333, 1, 0); each coordinate's sd is below 1.5 / sqrt(n).
  mean /= n;
  EXPECT_LT((mean - Eigen::Vector3d(16.0 / 3, 1.0, 0.0)).norm(), 6 * 1.5 / std::sqrt(n));
}

TEST(SamplePointInFace, UsesExactlyTwoDrawsAndFoldsTheUpperHalf) {
  const TriangleMesh mesh = TwoTriangles();
  Rng rng(5), copy(5);
  const SurfacePoint p = SamplePointInFace(mesh, 0, rng);
  double r1 = Uniform01(copy), r2 = Uniform01(copy);
  if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
  EXPECT_EQ(p.alpha1, r1);
  EXPECT_EQ(p.alpha2, r2);
  EXPECT_EQ(rng(), copy());
}

TEST(SampleSurfacePoint, DrawsFaceThenPointInThatOrder) {
  const TriangleMesh mesh = TwoTriangles();
  Rng rng(8), copy(8);
  const SurfacePoint p = SampleSurfacePoint(mesh, rng);
  const double u = Uniform01(copy);
  EXPECT_EQ(p.face, u < 0.25 ? 0 : 1);
  const SurfacePoint q = SamplePointInFace(mesh, p.face, copy);
  EXPECT_EQ(p.alpha1, q.alpha1);
  EXPECT_EQ(p.alpha2, q.alpha2);
  // Same seed, same points.
  Rng a(123), b(123);
  for (int i = 0; i < 100; ++i) {
    const SurfacePoint x = SampleSurfacePoint(mesh, a), y = SampleSurfacePoint(mesh, b);
    EXPECT_EQ(x.face, y.face);
    EXPECT_EQ(x.alpha1, y.alpha1);
  }
}

// A strip of n triangles whose areas grow geometrically by `ratio`: most faces share a few guide
// buckets, a few faces span many.
TriangleMesh UnevenStrip(int n, double ratio) {
  Eigen::MatrixX3d V(3 * n, 3);
  Eigen::MatrixX3i F(n, 3);
  double size = 1.0;
  for (int f = 0; f < n; ++f, size *= ratio) {
    V.row(3 * f) << 10.0 * f, 0, 0;
    V.row(3 * f + 1) << 10.0 * f + size, 0, 0;
    V.row(3 * f + 2) << 10.0 * f, 1, 0;
    F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  return TriangleMesh(V, F);
}

// The face of a draw u is the first one whose cumulative share exceeds u, as a binary search over
// the CDF gives, also for u on and next to the guide's bucket boundaries k / #F.
TEST(SampleSurfacePoint, GuideTableGivesTheBinarySearchFace) {
  const TriangleMesh mesh = UnevenStrip(200, 1.05);
  const Eigen::VectorXd& cdf = mesh.area_cdf();
  const int nf = mesh.num_faces();
  ASSERT_EQ(static_cast<int>(mesh.area_guide().size()), nf);
  auto expected = [&](double u) {
    const double* begin = cdf.data();
    return std::min<int>(static_cast<int>(std::upper_bound(begin, begin + nf, u) - begin), nf - 1);
  };
  std::vector<double> us;
  for (int k = 0; k < nf; ++k) {
    const double edge = static_cast<double>(k) / nf;
    us.push_back(edge);
    us.push_back(std::nextafter(edge, 0.0));
    us.push_back(std::nextafter(edge, 1.0));
  }
  for (int f = 0; f < nf; ++f) {
    us.push_back(cdf(f));
    us.push_back(std::nextafter(cdf(f), 0.0));
  }
  Rng rng(31);
  for (int i = 0; i < 20000; ++i) us.push_back(Uniform01(rng));
  for (const double u : us) {
    if (!(u >= 0.0 && u < 1.0)) continue;
    EXPECT_EQ(FaceOfDraw(mesh, u), expected(u)) << "u = " << u;
  }
}

}  // namespace
}  // namespace trigrasp

// Normal estimation and outward orientation on clouds with known normals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>

#include <filesystem>
#include <fstream>
#include <string>

#include "cloud/cloud_normals.h"
#include "cloud/point_cloud.h"
#include "cloud_test_shapes.h"
#include "trigrasp/error.h"
#include "trigrasp/internal/ply_check.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::cloud {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(EstimateNormals, SphereWithinAFewDegreesAndOutward) {
  Rng rng(11);
  const auto s = testing::SampleSphere(4000, 2.0, rng);
  const Eigen::MatrixX3d N = EstimateNormals(s.P);
  const NormalError e = CompareNormals(N, s.N);
  EXPECT_LT(e.mean_deg, 2.0);
  EXPECT_LT(e.max_deg, 8.0);
  EXPECT_EQ(e.flipped_fraction, 0.0);
  for (Eigen::Index i = 0; i < N.rows(); ++i) ASSERT_NEAR(N.row(i).norm(), 1.0, 1e-9);
}

TEST(EstimateNormals, RadiusNeighbourhoodOnTheSphere) {
  Rng rng(12);
  const auto s = testing::SampleSphere(4000, 1.0, rng);
  NormalOptions o;
  o.radius = 0.15;
  const NormalError e = CompareNormals(EstimateNormals(s.P, o), s.N);
  EXPECT_LT(e.mean_deg, 2.0);
  EXPECT_EQ(e.flipped_fraction, 0.0);
}

// Away from the edges a face's normal is exact; within a neighbourhood of an edge the plane fit
// averages the two faces (up to 45 degrees on the edge itself), which the mean over all points
// shows and the far-from-edge mean does not.
TEST(EstimateNormals, CubeFacesExactEdgesBlended) {
  Rng rng(13);
  const auto s = testing::SampleCube(6000, 1.0, rng);
  const Eigen::MatrixX3d N = EstimateNormals(s.P);
  const NormalError all = CompareNormals(N, s.N);
  std::vector<int> inner;
  for (int i = 0; i < s.P.rows(); ++i) {
    if (s.edge_distance[i] > 0.25) inner.push_back(i);
  }
  ASSERT_GT(inner.size(), 3000u);
  Eigen::MatrixX3d Ni(inner.size(), 3), Ti(inner.size(), 3);
  for (size_t k = 0; k < inner.size(); ++k) {
    Ni.row(k) = N.row(inner[k]);
    Ti.row(k) = s.N.row(inner[k]);
  }
  const NormalError face = CompareNormals(Ni, Ti);
  EXPECT_LT(face.max_deg, 0.01);
  // Measured 5.27 and 81.2: near a corner the neighbourhood can lie mostly on another face, so
  // a normal there can be nearly that face's (up to 90 degrees); it is never flipped.
  EXPECT_LT(all.mean_deg, 6.0);
  EXPECT_LT(all.max_deg, 90.0);
  EXPECT_EQ(all.flipped_fraction, 0.0);
}

// The solid's centroid lies in the U's slot: orienting away from it would flip the slot walls.
TEST(OrientNormalsOutward, UShapeWithANarrowSlot) {
  Rng rng(14);
  const auto s = testing::SampleU(8000, 1.35, 0.3, rng);
  const Eigen::MatrixX3d N = EstimateNormals(s.P);
  const NormalError e = CompareNormals(N, s.N);
  EXPECT_EQ(e.flipped_fraction, 0.0);
  EXPECT_LT(e.mean_deg, 7.0);  // 6.48 measured, from the blended normals along the 16 edges

  // The centroid rule, for contrast: it gets the slot walls wrong.
  Eigen::MatrixX3d centroid = N;
  const Eigen::RowVector3d c = s.P.colwise().mean();
  for (Eigen::Index i = 0; i < centroid.rows(); ++i) {
    if (centroid.row(i).dot(s.P.row(i) - c) < 0) centroid.row(i) *= -1;
  }
  EXPECT_GT(CompareNormals(centroid, s.N).flipped_fraction, 0.02);
}

// A flipped start is undone: the orientation does not depend on the signs it is given.
TEST(OrientNormalsOutward, IndependentOfInputSigns) {
  Rng rng(15);
  const auto s = testing::SampleU(3000, 1.0, 1.0, rng);
  Eigen::MatrixX3d N = s.N;
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    if (UniformInt(rng, 2) == 0) N.row(i) *= -1;
  }
  OrientNormalsOutward(s.P, 12, &N);
  EXPECT_EQ(CompareNormals(N, s.N).max_deg, 0.0);
}

void ExpectOutwardOnDatasetMesh(const std::string& name) {
  const std::string path = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not generated yet";
  const TriangleMesh mesh = LoadMesh(path);
  Rng rng(16);
  const SampledCloud c = SampleCloud(mesh, {10000, 0.0}, rng);
  const NormalError e = CompareNormals(EstimateNormals(c.points), c.true_normals);
  // The teapot is four intersecting open parts (body, lid, spout, handle): samples of the spout
  // and handle inside the body have no outside, and 1.6% of its normals come out flipped.
  EXPECT_LT(e.flipped_fraction, 0.02) << name;
  EXPECT_LT(e.mean_deg, 10.0) << name;
}

TEST(OrientNormalsOutward, Teapot) { ExpectOutwardOnDatasetMesh("teapot.off"); }
TEST(OrientNormalsOutward, CShape) { ExpectOutwardOnDatasetMesh("c_shape.off"); }

TEST(EstimateNormals, TooFewPointsForTheNeighbourhood) {
  Rng rng(17);
  const auto s = testing::SampleSphere(10, 1.0, rng);
  EXPECT_THAT([&] { EstimateNormals(s.P); },
              ThrowsMessage<InputError>(
                  "10 points, fewer than the 16 neighbours a normal is fitted to (k 16)"));
  NormalOptions o;
  o.radius = 0.01;
  EXPECT_THAT([&] { EstimateNormals(s.P, o); },
              ThrowsMessage<InputError>(
                  HasSubstr("10 of 10 points have fewer than 3 neighbours within radius 0.01")));
  // k neighbours always exist; points on a line have no plane through them.
  Eigen::MatrixX3d line(20, 3);
  for (int i = 0; i < 20; ++i) line.row(i) << 0.01 * i, 0.0, 0.0;
  o.radius = 0.0;
  EXPECT_THAT([&] { EstimateNormals(line, o); },
              ThrowsMessage<InputError>(HasSubstr("20 of 20 points have no normal: their 16 "
                                                  "nearest neighbours coincide or lie on a line")));
  o.k = 2;
  EXPECT_THAT(
      [&] { EstimateNormals(s.P, o); },
      ThrowsMessage<InputError>("k must be at least 3 (a plane through the neighbours), got 2"));
  std::string why;
  o.k = 16;
  o.radius = -0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "radius must be finite and >= 0 (0: the k nearest points), got -0.5");
  o.radius = 0.0;
  o.orient_k = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "orient_k must be at least 1, got 0");
}

class CloudFile : public ::testing::Test {
 protected:
  // One folder per process (ctest runs the test cases of this file in parallel), removed when the
  // case ends.
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::filesystem::create_directories(dir_);
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  const std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                                     ("trigrasp_cloud_normals_test_" + std::to_string(::getpid()));
  static std::string Pcd(int n, const std::string& body) {
    return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
           std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) +
           "\nDATA ascii\n" + body;
  }
};

TEST_F(CloudFile, ReadsAsciiPcdAndRoundTripsBinaryPcdAndPly) {
  const std::string path = Write("three.pcd", Pcd(3, "0 0 0\n1 0 0\n0 2 0.5\n"));
  const Eigen::MatrixX3d P = LoadPointCloud(path);
  ASSERT_EQ(P.rows(), 3);
  EXPECT_EQ(P(2, 1), 2.0);
  EXPECT_EQ(P(2, 2), 0.5);
  for (const char* ext : {".pcd", ".PLY"}) {
    const std::string out = Write(std::string("copy") + ext, "");
    WritePointCloud(out, P);
    EXPECT_EQ(LoadPointCloud(out), P) << ext;
  }
}

TEST_F(CloudFile, CoordinatesInEveryStoredTypeReadAsTheirValues) {
  // Doubles (as Open3D writes a PLY), integers and floats beside extra fields: each coordinate is
  // its stored value, at full precision for a double.
  const double x = 0.1234567890123;  // not a float
  const std::string ply = Write(
      "double.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nend_header\n0.1234567890123 -2 3e-3 7\n1 2 3 9\n");
  const Eigen::MatrixX3d P = LoadPointCloud(ply);
  ASSERT_EQ(P.rows(), 2);
  EXPECT_EQ(P(0, 0), x);
  EXPECT_EQ(P(0, 1), -2.0);
  EXPECT_EQ(P(0, 2), 3e-3);
  EXPECT_EQ(P(1, 2), 3.0);
  const std::string pcd =
      Write("mixed.pcd",
            "VERSION 0.7\nFIELDS i x y z\nSIZE 4 8 4 2\nTYPE U F F I\nCOUNT 1 1 1 1\nWIDTH 2\n"
            "HEIGHT 1\nPOINTS 2\nDATA ascii\n5 0.1234567890123 0.5 -7\n6 1 2 3\n");
  const Eigen::MatrixX3d Q = LoadPointCloud(pcd);
  ASSERT_EQ(Q.rows(), 2);
  EXPECT_EQ(Q(0, 0), x);
  EXPECT_EQ(Q(0, 1), 0.5);
  EXPECT_EQ(Q(0, 2), -7.0);
  EXPECT_EQ(Q(1, 0), 1.0);
}

TEST_F(CloudFile, NanPointsAreRefusedWithTheirCount) {
  const std::string path = Write("nan.pcd", Pcd(4, "0 0 0\nnan nan nan\n1 1 1\n2 nan 0\n"));
  EXPECT_THAT([&] { LoadPointCloud(path); },
              ThrowsMessage<InputError>(
                  path + ": 2 of 4 points are not finite (NaN or infinite); remove them first"));
}

TEST_F(CloudFile, NoPoints) {
  const std::string path = Write("empty.pcd", Pcd(0, ""));
  // PCL reads "POINTS 0" as an empty cloud (status 0); the loader refuses it.
  EXPECT_THAT([&] { LoadPointCloud(path); }, ThrowsMessage<InputError>(path + ": no points"));
  const std::string ply =
      Write("empty.ply",
            "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
            "y\nproperty float z\nend_header\n");
  EXPECT_THAT([&] { LoadPointCloud(ply); }, ThrowsMessage<InputError>(ply + ": no points"));
}

TEST_F(CloudFile, APlyThatTheMeshLoadersCheckRefusesIsNotHandedToPcl) {
  // A vertex count far beyond the file's bytes, which PCL's reader would take as negative and
  // allocate: the mesh loader's PLY check refuses it first, and its reason is the message's.
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float "
      "y\nproperty float z\nend_header\n0 0 0\n";
  const std::string reason = internal::PlyProblem(text);
  ASSERT_FALSE(reason.empty());
  const std::string path = Write("huge.ply", text);
  EXPECT_THAT([&] { LoadPointCloud(path); },
              ThrowsMessage<InputError>(path + ": cannot read the point cloud (" + reason + ")"));
  // A file that passes the check has no problem to report.
  EXPECT_EQ(internal::PlyProblem("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n0 0 0\n"),
            "");
}

TEST_F(CloudFile, MissingUnreadableOrUnknown) {
  EXPECT_THAT([] { LoadPointCloud("/nonexistent/cloud.pcd"); },
              ThrowsMessage<InputError>("/nonexistent/cloud.pcd: cannot open file"));
  const std::string garbage = Write("garbage.pcd", "this is not a point cloud\n");
  EXPECT_THAT([&] { LoadPointCloud(garbage); },
              ThrowsMessage<InputError>(HasSubstr(garbage + ": cannot read the point cloud")));
  EXPECT_THAT([] { LoadPointCloud("cloud.xyz"); },
              ThrowsMessage<InputError>(
                  "cloud.xyz: unknown point-cloud extension '.xyz' (expected .pcd or .ply)"));
}

}  // namespace
}  // namespace trigrasp::cloud

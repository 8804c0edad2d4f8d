// datasets/meshes/native/: each variant is x' = s x + t of its metric mesh with the same faces, as
// datasets/native_frames.json says (datasets/native_frames.py writes both).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct OffText {
  std::vector<double> coordinates;  // x y z per vertex
  std::vector<std::string> faces;   // each face line as written
};

OffText ReadOff(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string magic;
  long nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  EXPECT_EQ(magic, "OFF") << path;
  OffText off;
  off.coordinates.resize(3 * nv);
  for (double& c : off.coordinates) in >> c;
  std::string line;
  std::getline(in, line);
  for (long f = 0; f < nf && std::getline(in, line); ++f) off.faces.push_back(line);
  EXPECT_EQ(static_cast<long>(off.faces.size()), nf) << path;
  return off;
}

TEST(NativeFrames, EachVariantIsItsMetricMeshScaledAndMoved) {
  const std::string root = TRIGRASP_SOURCE_DIR;
  std::ifstream in(root + "/datasets/meshes/native/native_frames.json");
  ASSERT_TRUE(in);
  const nlohmann::json variants = nlohmann::json::parse(in);
  ASSERT_EQ(variants.size(), 6u);
  for (const auto& [name, v] : variants.items()) {
    SCOPED_TRACE(name);
    const OffText source = ReadOff(root + "/" + v["source"].get<std::string>());
    const OffText variant = ReadOff(root + "/" + v["file"].get<std::string>());
    const double s = v["scale"];
    ASSERT_GT(s, 0.0);
    ASSERT_EQ(variant.coordinates.size(), source.coordinates.size());
    EXPECT_EQ(variant.faces, source.faces);
    for (std::size_t i = 0; i < source.coordinates.size(); ++i) {
      const double expected = s * source.coordinates[i] + v["translation"][i % 3].get<double>();
      EXPECT_NEAR(variant.coordinates[i], expected, 1e-15 * std::max(1.0, std::abs(expected)));
    }
  }
}

// The frames the fidelity study relies on: the unit sphere at the origin, the cube [0, 1]^3.
TEST(NativeFrames, UnitSphereAndUnitCube) {
  const std::string root = TRIGRASP_SOURCE_DIR;
  const OffText sphere = ReadOff(root + "/datasets/meshes/native/sphere_unit.off");
  for (std::size_t i = 0; i < sphere.coordinates.size(); i += 3) {
    const double r =
        std::hypot(sphere.coordinates[i], sphere.coordinates[i + 1], sphere.coordinates[i + 2]);
    EXPECT_NEAR(r, 1.0, 1e-14);
  }
  const OffText cube = ReadOff(root + "/datasets/meshes/native/cube_unit.off");
  for (const double c : cube.coordinates) EXPECT_TRUE(c == 0.0 || c == 1.0) << c;
}

}  // namespace

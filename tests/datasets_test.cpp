#include "datasets/datasets.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::datasets {
namespace {

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

constexpr double kOnPatch = 1e-9;  // metres

const std::map<std::string, int> kPaperTriangles = {
    {"joystick", 1134}, {"c_shape", 96}, {"teapot", 992}, {"cube", 12}, {"sphere", 960}};

std::string MeshDir() { return std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Off {
  std::vector<Vec3> V;
  std::vector<Face> F;
};

// A strict reader of the triangle OFF files the generator writes (no comments).
Off ParseOff(const std::string& text) {
  std::istringstream in(text);
  std::string magic;
  int nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  EXPECT_EQ(magic, "OFF");
  Off off;
  off.V.resize(nv);
  for (Vec3& v : off.V) in >> v.x() >> v.y() >> v.z();
  off.F.resize(nf);
  for (Face& f : off.F) {
    int k = 0;
    in >> k >> f[0] >> f[1] >> f[2];
    EXPECT_EQ(k, 3);
    for (int i : f) EXPECT_TRUE(i >= 0 && i < nv) << i;
  }
  EXPECT_FALSE(in.fail());
  return off;
}

struct Dataset {
  Off off;
  nlohmann::json patches;
  std::vector<int> face_patch;
};

// The committed files, read once.
const std::map<std::string, Dataset>& Committed() {
  static const std::map<std::string, Dataset> datasets = [] {
    std::map<std::string, Dataset> out;
    for (const std::string& name : DatasetNames()) {
      Dataset d;
      d.off = ParseOff(ReadFile(MeshDir() + "/" + name + ".off"));
      d.patches = nlohmann::json::parse(ReadFile(MeshDir() + "/" + name + ".patches.json"));
      d.face_patch = d.patches.at("face_patch").get<std::vector<int>>();
      out[name] = d;
    }
    return out;
  }();
  return datasets;
}

Vec3 J3(const nlohmann::json& j) { return Vec3(j.at(0), j.at(1), j.at(2)); }

Vec3 FaceCross(const Off& m, const Face& f) {
  return (m.V[f[1]] - m.V[f[0]]).cross(m.V[f[2]] - m.V[f[0]]);
}

// Volume by the divergence theorem: sum over faces of v0 . (v1 x v2) / 6.
double SignedVolume(const Off& m, const Vec3& origin = Vec3::Zero()) {
  double six = 0.0;
  for (const Face& f : m.F) {
    six += (m.V[f[0]] - origin).dot((m.V[f[1]] - origin).cross(m.V[f[2]] - origin));
  }
  return six / 6.0;
}

struct EdgeCounts {
  int boundary = 0;
  int non_manifold = 0;
  int same_direction = 0;  // interior edges whose two faces run the same way (inconsistent)
  int components = 0;
};

EdgeCounts CountEdges(const Off& m) {
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;  // face, forward
  for (size_t i = 0; i < m.F.size(); ++i) {
    for (int e = 0; e < 3; ++e) {
      const int a = m.F[i][e], b = m.F[i][(e + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({static_cast<int>(i), a < b});
    }
  }
  std::vector<int> parent(m.F.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  EdgeCounts c;
  for (const auto& [edge, users] : edges) {
    if (users.size() == 1) ++c.boundary;
    if (users.size() > 2) ++c.non_manifold;
    if (users.size() == 2 && users[0].second == users[1].second) ++c.same_direction;
    for (const auto& u : users) parent[find(u.first)] = find(users[0].first);
  }
  for (size_t i = 0; i < m.F.size(); ++i) c.components += find(static_cast<int>(i)) == int(i);
  return c;
}

// Bicubic Bezier P(u, v) = sum B_i(u) B_j(v) P[i * 4 + j] and its partial derivatives.
struct Bezier {
  std::array<Vec3, 16> P;
  static std::array<double, 4> B(double t) {
    const double s = 1 - t;
    return {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  }
  static std::array<double, 4> dB(double t) {
    const double s = 1 - t;
    return {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
  }
  Vec3 Eval(double u, double v, int du = 0, int dv = 0) const {
    const auto bu = du ? dB(u) : B(u), bv = dv ? dB(v) : B(v);
    Vec3 p = Vec3::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) p += bu[i] * bv[j] * P[i * 4 + j];
    return p;
  }
  // The (u, v) in [0, 1]^2 nearest to x by Gauss-Newton from each grid parameter of a 4 x 4
  // tessellation; returns the distance reached and the parameter.
  double Closest(const Vec3& x, Eigen::Vector2d* uv) const {
    double best = INFINITY;
    for (int gi = 0; gi <= 4; ++gi) {
      for (int gj = 0; gj <= 4; ++gj) {
        Eigen::Vector2d p(gi / 4.0, gj / 4.0);
        for (int it = 0; it < 30; ++it) {
          const Vec3 r = Eval(p.x(), p.y()) - x;
          if (r.norm() < best) {
            best = r.norm();
            *uv = p;
          }
          if (r.norm() < 1e-14) break;
          Eigen::Matrix<double, 3, 2> J;
          J << Eval(p.x(), p.y(), 1, 0), Eval(p.x(), p.y(), 0, 1);
          const Eigen::Vector2d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
          if (!step.allFinite()) break;
          p = (p + step).cwiseMax(0.0).cwiseMin(1.0);
        }
        if (best < 1e-14) return best;
      }
    }
    return best;
  }
};

Bezier BezierOf(const nlohmann::json& patch) {
  Bezier b;
  for (int i = 0; i < 16; ++i) b.P[i] = J3(patch.at("control_points").at(i));
  return b;
}

// Distance of x from an analytic plane, cylinder or sphere patch.
double Distance(const nlohmann::json& patch, const Vec3& x) {
  const std::string kind = patch.at("kind");
  if (kind == "plane") return std::abs((x - J3(patch["point"])).dot(J3(patch["normal"])));
  if (kind == "cylinder") {
    const Vec3 d = x - J3(patch["axis_point"]), a = J3(patch["axis_direction"]);
    return std::abs((d - d.dot(a) * a).norm() - patch["radius"].get<double>());
  }
  if (kind == "sphere")
    return std::abs((x - J3(patch["center"])).norm() - patch["radius"].get<double>());
  ADD_FAILURE() << "no distance for kind " << kind;
  return INFINITY;
}

// The outward unit normal of the analytic patch at the face's centre: for a Bezier patch at the
// mean of its vertices' parameters (the facet's own parameter centre; the point nearest the
// centroid can be far from it where a coarse facet cuts across a tight curl, as at the spout).
Vec3 OutwardNormal(const nlohmann::json& patch, const std::array<Vec3, 3>& face) {
  const std::string kind = patch.at("kind");
  const Vec3 x = (face[0] + face[1] + face[2]) / 3.0;
  if (kind == "plane") return J3(patch["normal"]);
  if (kind == "cylinder") {
    const Vec3 d = x - J3(patch["axis_point"]), a = J3(patch["axis_direction"]);
    return (d - d.dot(a) * a).normalized();
  }
  if (kind == "sphere") return (x - J3(patch["center"])).normalized();
  const Bezier b = BezierOf(patch);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vec3& v : face) {
    Eigen::Vector2d uv;
    b.Closest(v, &uv);
    mean += uv / 3.0;
  }
  return patch["orientation"].get<int>() *
         b.Eval(mean.x(), mean.y(), 1, 0).cross(b.Eval(mean.x(), mean.y(), 0, 1)).normalized();
}

TEST(Datasets, GeneratorReproducesTheCommittedFiles) {
  const std::vector<DatasetFiles> files = BuildDatasets();
  ASSERT_EQ(files.size(), 5u);
  const fs::path dir = fs::path(::testing::TempDir()) / "trigrasp_datasets_generated";
  fs::remove_all(dir);
  WriteDatasets(files, dir.string());
  for (const DatasetFiles& f : files) {
    for (const std::string ext : {".off", ".patches.json"}) {
      const std::string committed = ReadFile(MeshDir() + "/" + f.name + ext);
      EXPECT_EQ(ReadFile((dir / (f.name + ext)).string()), committed) << f.name << ext;
      EXPECT_EQ(ext == ".off" ? f.off : f.patches_json, committed) << f.name << ext;
    }
  }
  fs::remove_all(dir);
}

TEST(Datasets, TriangleCountsAreTheTableOnes) {
  for (const auto& [name, count] : kPaperTriangles) {
    EXPECT_EQ(static_cast<int>(Committed().at(name).off.F.size()), count) << name;
  }
}

TEST(Datasets, AllButTheTeapotAreClosedAndConsistentlyOriented) {
  for (const auto& [name, d] : Committed()) {
    const EdgeCounts c = CountEdges(d.off);
    EXPECT_EQ(c.non_manifold, 0) << name;
    EXPECT_EQ(c.same_direction, 0) << name;
    if (name == "teapot") {
      EXPECT_GT(c.boundary, 0) << name;
      EXPECT_GT(c.components, 1) << name;
    } else {
      EXPECT_EQ(c.boundary, 0) << name;
      EXPECT_EQ(c.components, 1) << name;
    }
  }
}

TEST(Datasets, ClosedMeshesEncloseTheExpectedPositiveVolume) {
  const auto& c = Committed();
  EXPECT_NEAR(SignedVolume(c.at("cube").off), std::pow(0.05, 3), 1e-15);
  // The C shape: a 0.08 x 0.10 block less the 0.055 x 0.05 slot, 0.04 deep.
  EXPECT_NEAR(SignedVolume(c.at("c_shape").off), (0.08 * 0.10 - 0.055 * 0.05) * 0.04, 1e-15);
  // A polyhedron inscribed in the 4 cm sphere: a little less than the ball.
  const double ball = 4.0 / 3.0 * M_PI * std::pow(0.04, 3);
  EXPECT_LT(SignedVolume(c.at("sphere").off), ball);
  EXPECT_GT(SignedVolume(c.at("sphere").off), 0.95 * ball);
  // The joystick: at least its base (10 x 10 x 5 cm), at most base + full stick + full knob.
  const double joystick = SignedVolume(c.at("joystick").off);
  EXPECT_GT(joystick, 0.1 * 0.1 * 0.05);
  EXPECT_LT(joystick, 0.1 * 0.1 * 0.05 + M_PI * 0.0225 * 0.0225 * 0.105 +
                          4.0 / 3.0 * M_PI * std::pow(0.03, 3));
}

// The teapot is open, but its holes are small (the spout and handle ends, the lid's seam): the
// divergence-theorem volume is nearly independent of the origin, and positive only when the faces
// point outward (about 1.6 litres at this scale).
TEST(Datasets, TheTeapotsFacesPointOutward) {
  const Off& teapot = Committed().at("teapot").off;
  const double at_origin = SignedVolume(teapot);
  EXPECT_GT(at_origin, 1.2e-3);
  EXPECT_LT(at_origin, 2.0e-3);
  EXPECT_NEAR(SignedVolume(teapot, Vec3(0.05, 0.05, 0.1)), at_origin, 0.05 * at_origin);
}

TEST(Datasets, EveryFaceHasAPatch) {
  for (const auto& [name, d] : Committed()) {
    EXPECT_EQ(d.patches.at("object"), name);
    EXPECT_EQ(d.patches.at("units"), "m");
    ASSERT_EQ(d.face_patch.size(), d.off.F.size()) << name;
    const int n = static_cast<int>(d.patches.at("patches").size());
    for (int i = 0; i < n; ++i) EXPECT_EQ(d.patches["patches"][i].at("id"), i) << name;
    std::vector<int> used(n, 0);
    for (int id : d.face_patch) {
      ASSERT_TRUE(id >= 0 && id < n) << name << " patch id " << id;
      ++used[id];
    }
    for (int i = 0; i < n; ++i) EXPECT_GT(used[i], 0) << name << " patch " << i << " unused";
  }
  const std::map<std::string, int> patch_counts = {
      {"joystick", 8}, {"c_shape", 10}, {"teapot", 32}, {"cube", 6}, {"sphere", 1}};
  for (const auto& [name, n] : patch_counts) {
    EXPECT_EQ(Committed().at(name).patches["patches"].size(), static_cast<size_t>(n)) << name;
  }
}

TEST(Datasets, EveryVertexLiesOnThePatchesOfItsFaces) {
  for (const auto& [name, d] : Committed()) {
    const auto& patches = d.patches["patches"];
    int checked = 0;
    for (size_t i = 0; i < d.off.F.size(); ++i) {
      const auto& patch = patches[d.face_patch[i]];
      for (int v : d.off.F[i]) {
        const Vec3& x = d.off.V[v];
        double distance;
        if (patch["kind"] == "bezier") {
          Eigen::Vector2d uv;
          distance = BezierOf(patch).Closest(x, &uv);
        } else {
          distance = Distance(patch, x);
        }
        EXPECT_LT(distance, kOnPatch)
            << name << " face " << i << " vertex " << v << " on " << patch["name"];
        ++checked;
      }
    }
    EXPECT_EQ(checked, 3 * static_cast<int>(d.off.F.size()));
  }
}

TEST(Datasets, FaceNormalsPointOutOfTheirPatches) {
  for (const auto& [name, d] : Committed()) {
    const auto& patches = d.patches["patches"];
    for (size_t i = 0; i < d.off.F.size(); ++i) {
      const Face& f = d.off.F[i];
      const Vec3 n = FaceCross(d.off, f).normalized();
      const auto& patch = patches[d.face_patch[i]];
      const std::array<Vec3, 3> face = {d.off.V[f[0]], d.off.V[f[1]], d.off.V[f[2]]};
      // Coarse facets of curved patches lean; the sign is what must hold.
      EXPECT_GT(n.dot(OutwardNormal(patch, face)), patch["kind"] == "plane" ? 1 - 1e-9 : 0.2)
          << name << " face " << i << " on " << patch["name"];
    }
  }
}

// Plane patches: each face of the patch lies inside its polygon (counter-clockwise seen from
// outside), and the faces tile it: their areas add up to the polygon's.
TEST(Datasets, PlanarFacesTileTheirPolygons) {
  for (const std::string name : {"cube", "c_shape"}) {
    const Dataset& d = Committed().at(name);
    const auto& patches = d.patches["patches"];
    std::vector<double> area(patches.size(), 0.0);
    for (size_t i = 0; i < d.off.F.size(); ++i)
      area[d.face_patch[i]] += FaceCross(d.off, d.off.F[i]).norm() / 2;
    for (size_t p = 0; p < patches.size(); ++p) {
      const Vec3 n = J3(patches[p]["normal"]);
      Vec3 twice = Vec3::Zero();
      const auto& polygon = patches[p]["polygon"];
      for (size_t k = 0; k < polygon.size(); ++k) {
        twice += J3(polygon[k]).cross(J3(polygon[(k + 1) % polygon.size()]));
      }
      EXPECT_NEAR(twice.dot(n) / 2, area[p], 1e-15) << name << " " << patches[p]["name"];
      EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    }
  }
}

TEST(Datasets, TheLoaderReadsEachMeshAsWritten) {
  for (const auto& [name, d] : Committed()) {
    const TriangleMesh mesh = LoadMesh(MeshDir() + "/" + name + ".off");
    EXPECT_EQ(mesh.num_faces(), kPaperTriangles.at(name)) << name;
    EXPECT_EQ(mesh.closed(), name != "teapot") << name;
    EXPECT_EQ(mesh.diagnostics().degenerate_faces_dropped, 0) << name;
    if (mesh.closed()) {
      ASSERT_TRUE(mesh.volume().has_value());
      EXPECT_NEAR(*mesh.volume(), SignedVolume(d.off), 1e-12) << name;
      EXPECT_FALSE(mesh.diagnostics().reoriented) << name;
    }
    EXPECT_EQ(mesh.diagnostics().boundary_edges, CountEdges(d.off).boundary) << name;
  }
}

}  // namespace
}  // namespace trigrasp::datasets

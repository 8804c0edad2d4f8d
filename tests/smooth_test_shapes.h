#pragma once

// Tiny objects with their patch files for the smooth-baseline tests: a cube [-1, 1]^3 as six
// planes (two triangles per face) and a unit sphere as one sphere patch (an octahedron's faces).
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "smooth_ipopt/patch.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::smooth::testing {

inline Eigen::Vector3d CubeVertex(int i) {
  return Eigen::Vector3d((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
}

// Quads ccw from outside and their outward normals.
inline const int kCubeQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
inline const double kCubeNormals[6][3] = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                          {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};

inline nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The cube's patches file (face_patch per triangle of CubeMesh).
inline std::string CubePatchesJson() {
  nlohmann::json patches = nlohmann::json::array();
  nlohmann::json face_patch = nlohmann::json::array();
  for (int q = 0; q < 6; ++q) {
    nlohmann::json polygon = nlohmann::json::array();
    for (int k = 0; k < 4; ++k) polygon.push_back(Vec(CubeVertex(kCubeQuads[q][k])));
    patches.push_back({{"id", 10 + q},
                       {"kind", "plane"},
                       {"name", "face" + std::to_string(q)},
                       {"point", Vec(CubeVertex(kCubeQuads[q][0]))},
                       {"normal", {kCubeNormals[q][0], kCubeNormals[q][1], kCubeNormals[q][2]}},
                       {"polygon", polygon}});
    face_patch.push_back(10 + q);
    face_patch.push_back(10 + q);
  }
  return nlohmann::json{
      {"object", "cube"}, {"units", "m"}, {"patches", patches}, {"face_patch", face_patch}}
      .dump();
}

inline TriangleMesh CubeMesh() {
  Eigen::MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i) V.row(i) = CubeVertex(i).transpose();
  Eigen::MatrixX3i F(12, 3);
  std::vector<int> ids;
  for (int q = 0; q < 6; ++q) {
    const int* a = kCubeQuads[q];
    F.row(2 * q) << a[0], a[1], a[2];
    F.row(2 * q + 1) << a[0], a[2], a[3];
    ids.push_back(10 + q);
    ids.push_back(10 + q);
  }
  return TriangleMesh(V, F, ids);
}

inline std::string SpherePatchesJson() {
  return nlohmann::json{
      {"object", "sphere"},
      {"units", "m"},
      {"patches", {{{"id", 0}, {"kind", "sphere"}, {"center", {0, 0, 0}}, {"radius", 1.0}}}},
      {"face_patch", std::vector<int>(8, 0)}}
      .dump();
}

inline TriangleMesh OctahedronMesh() {
  Eigen::MatrixX3d V(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  Eigen::MatrixX3i F(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return TriangleMesh(V, F, std::vector<int>(8, 0));
}

}  // namespace trigrasp::smooth::testing

#pragma once

// A mesh written in every encoding the loader reads, for the tests and the benchmarks: OFF and
// OBJ (WriteMesh), ASCII and binary PLY (double coordinates, shared vertices), ASCII and binary
// STL (float coordinates, one triangle per facet).

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::testing_meshes {

template <typename T>
inline void Append(std::string& s, T x) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &x, sizeof(T));  // little-endian host
  s.append(bytes, sizeof(T));
}

inline std::string Full(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", x);  // exact for a double
  return text;
}

// Writes STEM.off, STEM.obj, STEM_ascii.ply, STEM_binary.ply, STEM_ascii.stl and
// STEM_binary.stl. The ASCII STL has `stl_digits` significant digits: 17 give the float
// coordinates exactly (as the binary one has them), 9 the shortest text that reads back to the
// same floats.
inline void WriteEncodings(const TriangleMesh& mesh, const std::string& stem, int stl_digits = 17) {
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const std::string header = "ply\nformat %s 1.0\nelement vertex " + std::to_string(V.rows()) +
                             "\nproperty double x\nproperty double y\nproperty double z\n"
                             "element face " +
                             std::to_string(F.rows()) +
                             "\nproperty list uchar int vertex_indices\nend_header\n";
  auto ply_header = [&](const std::string& format) {
    std::string h = header;
    h.replace(h.find("%s"), 2, format);
    return h;
  };
  std::string ascii = ply_header("ascii"), binary = ply_header("binary_little_endian");
  for (int v = 0; v < V.rows(); ++v) {
    ascii += Full(V(v, 0)) + " " + Full(V(v, 1)) + " " + Full(V(v, 2)) + "\n";
    for (int k = 0; k < 3; ++k) Append<double>(binary, V(v, k));
  }
  for (int f = 0; f < F.rows(); ++f) {
    ascii += "3 " + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " +
             std::to_string(F(f, 2)) + "\n";
    Append<std::uint8_t>(binary, 3);
    for (int k = 0; k < 3; ++k) Append<std::int32_t>(binary, F(f, k));
  }
  std::ofstream(stem + "_ascii.ply", std::ios::binary) << ascii;
  std::ofstream(stem + "_binary.ply", std::ios::binary) << binary;
  std::string stl_ascii = "solid mesh\n", stl_binary(80, ' ');
  Append<std::uint32_t>(stl_binary, static_cast<std::uint32_t>(F.rows()));
  for (int f = 0; f < F.rows(); ++f) {
    stl_ascii += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) Append<float>(stl_binary, 0.0f);
    for (int k = 0; k < 3; ++k) {
      stl_ascii += "vertex";
      for (int j = 0; j < 3; ++j) {
        const float x = static_cast<float>(V(F(f, k), j));
        char text[24];
        std::snprintf(text, sizeof(text), " %.*g", stl_digits, x);
        stl_ascii += text;
        Append<float>(stl_binary, x);
      }
      stl_ascii += "\n";
    }
    stl_ascii += "endloop\nendfacet\n";
    Append<std::uint16_t>(stl_binary, 0);
  }
  std::ofstream(stem + "_ascii.stl", std::ios::binary) << stl_ascii + "endsolid mesh\n";
  std::ofstream(stem + "_binary.stl", std::ios::binary) << stl_binary;
  WriteMesh(mesh, stem + ".off");
  WriteMesh(mesh, stem + ".obj");
}

}  // namespace trigrasp::testing_meshes

// The five paper objects, one builder each, with the text output and patch geometry they share.
// Longer than one room: each builder is a self-contained construction (read it alone), and the
// shared helpers are small; splitting per object would spread one generator over five files.
#include "datasets/datasets.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <utility>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::datasets {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

constexpr double kPi = 3.14159265358979323846;
// A vertex or face is on a plane when it is this close (metres, objects are ~0.1 m).
constexpr double kOnSurface = 1e-9;
// Teapot vertices closer than this are one vertex (patch seams evaluate the same control points).
constexpr double kMergeDistance = 1e-12;

// The scales from the construction units to metres.
constexpr double kJoystickScale = 0.05;  // base 10 x 10 x 5 cm, knob 6 cm across, 17 cm tall
constexpr double kTeapotScale = 0.04;    // 12.6 cm tall, 25.7 cm from spout tip to handle
constexpr double kCubeSide = 0.05;
constexpr double kSphereRadius = 0.04;

struct Mesh {
  std::vector<Vec3> V;
  std::vector<Face> F;
};

// ---------------------------------------------------------------------------------------------
// Text output: every number in its shortest form that reads back to the same double.

std::string Num(double x) {
  if (x == 0.0) x = 0.0;  // no "-0"
  return FormatShortest(x);
}

std::string Vec(const Vec3& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

std::string Quote(const std::string& s) { return nlohmann::json(s).dump(); }

std::string OffText(const Mesh& mesh) {
  std::string out =
      "OFF\n" + std::to_string(mesh.V.size()) + " " + std::to_string(mesh.F.size()) + " 0\n";
  for (const Vec3& v : mesh.V) out += Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()) + "\n";
  for (const Face& f : mesh.F) {
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Analytic patches.

struct Patch {
  enum class Kind { kPlane, kCylinder, kSphere, kBezier } kind = Kind::kPlane;
  std::string name;
  // plane
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  std::vector<Vec3> polygon;
  std::string extra_json;  // further members, already formatted (", \"key\": value")
  // cylinder: axis_point, axis_direction, radius, height range along the axis
  Vec3 axis_point = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.0;
  double h0 = 0.0, h1 = 0.0;
  // sphere
  Vec3 center = Vec3::Zero();
  // bezier
  std::array<Vec3, 16> control{};
  int orientation = 1;

  double Distance(const Vec3& p) const {
    switch (kind) {
      case Kind::kPlane:
        return std::abs((p - point).dot(normal));
      case Kind::kCylinder: {
        const Vec3 d = p - axis_point;
        return std::abs((d - d.dot(axis) * axis).norm() - radius);
      }
      case Kind::kSphere:
        return std::abs((p - center).norm() - radius);
      case Kind::kBezier:
        break;
    }
    return 0.0;
  }
};

// Orders a planar polygon counter-clockwise seen from the side its normal points to.
std::vector<Vec3> CounterClockwise(std::vector<Vec3> polygon, const Vec3& normal) {
  Vec3 twice_area = Vec3::Zero();
  for (size_t i = 0; i < polygon.size(); ++i) {
    twice_area += polygon[i].cross(polygon[(i + 1) % polygon.size()]);
  }
  if (twice_area.dot(normal) < 0.0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

Patch PlanePatch(const std::string& name, const Vec3& normal, std::vector<Vec3> polygon) {
  Patch patch;
  patch.kind = Patch::Kind::kPlane;
  patch.name = name;
  patch.normal = normal.normalized();
  patch.point = polygon.front();
  patch.polygon = CounterClockwise(std::move(polygon), patch.normal);
  return patch;
}

// Whether `p` (on the patch's plane) lies inside its boundary polygon (even-odd rule in the
// plane's coordinates).
bool InsidePolygon(const Patch& patch, const Vec3& p) {
  const Vec3 n = patch.normal;
  const Vec3 t1 = n.unitOrthogonal();
  const Vec3 t2 = n.cross(t1);
  auto project = [&](const Vec3& q) {
    return Eigen::Vector2d((q - patch.point).dot(t1), (q - patch.point).dot(t2));
  };
  const Eigen::Vector2d x = project(p);
  bool inside = false;
  const size_t n_points = patch.polygon.size();
  for (size_t i = 0, j = n_points - 1; i < n_points; j = i++) {
    const Eigen::Vector2d a = project(patch.polygon[i]);
    const Eigen::Vector2d b = project(patch.polygon[j]);
    if ((a.y() > x.y()) != (b.y() > x.y()) &&
        x.x() < (b.x() - a.x()) * (x.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

std::string PatchJson(int id, const Patch& p) {
  std::string out = "{\"id\": " + std::to_string(id) + ", ";
  switch (p.kind) {
    case Patch::Kind::kPlane: {
      out += "\"kind\": \"plane\", \"name\": " + Quote(p.name) + ", \"point\": " + Vec(p.point) +
             ", \"normal\": " + Vec(p.normal) + ", \"polygon\": [";
      for (size_t i = 0; i < p.polygon.size(); ++i) out += (i ? ", " : "") + Vec(p.polygon[i]);
      out += "]";
      break;
    }
    case Patch::Kind::kCylinder:
      out += "\"kind\": \"cylinder\", \"name\": " + Quote(p.name) +
             ", \"axis_point\": " + Vec(p.axis_point) + ", \"axis_direction\": " + Vec(p.axis) +
             ", \"radius\": " + Num(p.radius) + ", \"height_range\": [" + Num(p.h0) + ", " +
             Num(p.h1) + "]";
      break;
    case Patch::Kind::kSphere:
      out += "\"kind\": \"sphere\", \"name\": " + Quote(p.name) + ", \"center\": " + Vec(p.center) +
             ", \"radius\": " + Num(p.radius);
      break;
    case Patch::Kind::kBezier: {
      out += "\"kind\": \"bezier\", \"name\": " + Quote(p.name) + ", \"control_points\": [";
      for (int i = 0; i < 16; ++i) out += (i ? ", " : "") + Vec(p.control[i]);
      out += "], \"orientation\": " + std::to_string(p.orientation);
      break;
    }
  }
  return out + p.extra_json + "}";
}

std::string PatchesText(const std::string& object, const std::vector<Patch>& patches,
                        const std::vector<int>& face_patch, const std::string& note) {
  std::string out = "{\n  \"object\": " + Quote(object) + ",\n  \"units\": \"m\",\n";
  out += "  \"note\": " + Quote(note) + ",\n  \"patches\": [\n";
  for (size_t i = 0; i < patches.size(); ++i) {
    out += "    " + PatchJson(static_cast<int>(i), patches[i]) +
           (i + 1 < patches.size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"face_patch\": [";
  for (size_t i = 0; i < face_patch.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(face_patch[i]);
  }
  return out + "]\n}\n";
}

// ---------------------------------------------------------------------------------------------
// Mesh helpers.

Vec3 FaceNormal(const Mesh& mesh, const Face& f) {
  return (mesh.V[f[1]] - mesh.V[f[0]]).cross(mesh.V[f[2]] - mesh.V[f[0]]);
}

double SignedVolume(const Mesh& mesh) {
  double six_volume = 0.0;
  for (const Face& f : mesh.F) six_volume += mesh.V[f[0]].dot(mesh.V[f[1]].cross(mesh.V[f[2]]));
  return six_volume / 6.0;
}

// Every edge used once in each direction (closed) or, for an open mesh, at most once in each.
void CheckOrientation(const Mesh& mesh, const std::string& name, bool closed) {
  std::map<std::pair<int, int>, int> directed;
  for (const Face& f : mesh.F) {
    for (int e = 0; e < 3; ++e) {
      if (++directed[{f[e], f[(e + 1) % 3]}] > 1) {
        throw InputError(name + ": edge " + std::to_string(f[e]) + "-" +
                         std::to_string(f[(e + 1) % 3]) + " is used twice in one direction");
      }
    }
  }
  if (!closed) return;
  for (const auto& [edge, count] : directed) {
    if (!directed.count({edge.second, edge.first})) {
      throw InputError(name + ": edge " + std::to_string(edge.first) + "-" +
                       std::to_string(edge.second) + " is a boundary edge of a closed object");
    }
  }
  if (SignedVolume(mesh) <= 0.0) throw InputError(name + ": the enclosed volume is not positive");
}

// Renumbers the vertices in the order the faces first use them, dropping unused ones.
Mesh Compact(const Mesh& mesh) {
  Mesh out;
  std::vector<int> map(mesh.V.size(), -1);
  for (const Face& f : mesh.F) {
    Face g;
    for (int k = 0; k < 3; ++k) {
      if (map[f[k]] < 0) {
        map[f[k]] = static_cast<int>(out.V.size());
        out.V.push_back(mesh.V[f[k]]);
      }
      g[k] = map[f[k]];
    }
    out.F.push_back(g);
  }
  return out;
}

// Sorts the faces by patch id, keeping the construction's order within a patch, then renumbers
// the vertices, so the files list each patch's faces together.
void SortByPatch(Mesh* mesh, std::vector<int>* face_patch) {
  std::vector<int> order(mesh->F.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return (*face_patch)[a] < (*face_patch)[b]; });
  Mesh sorted;
  sorted.V = mesh->V;
  std::vector<int> patches;
  for (int i : order) {
    sorted.F.push_back(mesh->F[i]);
    patches.push_back((*face_patch)[i]);
  }
  *mesh = Compact(sorted);
  *face_patch = patches;
}

SurfaceMesh ToSurfaceMesh(const Mesh& mesh) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vertices;
  for (const Vec3& v : mesh.V)
    vertices.push_back(sm.add_vertex(Kernel::Point_3(v.x(), v.y(), v.z())));
  for (const Face& f : mesh.F) {
    if (sm.add_face(vertices[f[0]], vertices[f[1]], vertices[f[2]]) == SurfaceMesh::null_face()) {
      throw InputError("cannot add a face to a CGAL surface mesh");
    }
  }
  return sm;
}

Mesh FromSurfaceMesh(const SurfaceMesh& sm) {
  Mesh mesh;
  std::map<SurfaceMesh::Vertex_index, int> index;
  for (SurfaceMesh::Vertex_index v : sm.vertices()) {
    index[v] = static_cast<int>(mesh.V.size());
    const Kernel::Point_3& p = sm.point(v);
    mesh.V.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  for (SurfaceMesh::Face_index f : sm.faces()) {
    Face face;
    int k = 0;
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k == 3) throw InputError("the CGAL union returned a face that is not a triangle");
      face[k++] = index.at(v);
    }
    if (k != 3) throw InputError("the CGAL union returned a face that is not a triangle");
    mesh.F.push_back(face);
  }
  return mesh;
}

// The union of closed triangle meshes, left to right. Corefinement changes its inputs, so each
// call works on copies.
Mesh Union(const std::vector<Mesh>& parts, const std::string& name) {
  SurfaceMesh result = ToSurfaceMesh(parts.front());
  for (size_t i = 1; i < parts.size(); ++i) {
    SurfaceMesh a = result;
    SurfaceMesh b = ToSurfaceMesh(parts[i]);
    SurfaceMesh out;
    if (!CGAL::Polygon_mesh_processing::corefine_and_compute_union(a, b, out)) {
      throw InputError(name + ": CGAL corefine_and_compute_union failed on part " +
                       std::to_string(i));
    }
    result = out;
  }
  return FromSurfaceMesh(result);
}

// An axis-aligned box as 12 triangles, outward.
Mesh Box(const Vec3& lo, const Vec3& hi) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.V.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  // Quads counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    mesh.F.push_back({q[0], q[1], q[2]});
    mesh.F.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

std::vector<Patch> BoxPatches(const Vec3& lo, const Vec3& hi) {
  std::vector<Patch> patches;
  const char* names[3][2] = {{"-x side", "+x side"}, {"-y side", "+y side"}, {"bottom", "top"}};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      std::vector<Vec3> polygon;
      for (int corner = 0; corner < 4; ++corner) {
        Vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[a] = (corner == 1 || corner == 2) ? hi[a] : lo[a];
        p[b] = corner >= 2 ? hi[b] : lo[b];
        polygon.push_back(p);
      }
      Vec3 normal = Vec3::Zero();
      normal[axis] = side ? 1.0 : -1.0;
      patches.push_back(PlanePatch(names[axis][side], normal, polygon));
    }
  }
  return patches;
}

// (cos, sin) of 2 pi k / n, exact at the quarter turns when 4 divides n, so that meridians and
// prism edges at the same quarter-turn angle lie exactly in one axis plane.
Eigen::Vector2d UnitCircle(int k, int n) {
  if (n % 4 != 0) return {std::cos(2.0 * kPi * k / n), std::sin(2.0 * kPi * k / n)};
  const int quarter = n / 4;
  const int q = (k / quarter) % 4, r = k % quarter;
  const double c = r == 0 ? 1.0 : std::cos(2.0 * kPi * r / n);
  const double s = r == 0 ? 0.0 : std::sin(2.0 * kPi * r / n);
  switch (q) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

// A UV sphere: `segments` around the z axis, `rings` from pole to pole; the polar rows are fans.
Mesh UvSphere(const Vec3& center, double radius, int segments, int rings) {
  Mesh mesh;
  mesh.V.push_back(center + Vec3(0, 0, radius));
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const Eigen::Vector2d cs = UnitCircle(j, segments);
      mesh.V.push_back(center + radius * Vec3(std::sin(theta) * cs.x(), std::sin(theta) * cs.y(),
                                              std::cos(theta)));
    }
  }
  mesh.V.push_back(center - Vec3(0, 0, radius));
  const int south = static_cast<int>(mesh.V.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) mesh.F.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.F.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      mesh.F.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < segments; ++j) {
    mesh.F.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  }
  return mesh;
}

// A prism over a regular `sides`-gon around the z axis, caps as fans from their centres; vertex j
// at the angle 2 pi (j + phase) / sides.
Mesh Cylinder(double radius, double z0, double z1, int sides, double phase) {
  Mesh mesh;
  for (int j = 0; j < sides; ++j) {
    const double phi = 2.0 * kPi * (j + phase) / sides;
    const Eigen::Vector2d cs = radius * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    mesh.V.emplace_back(cs.x(), cs.y(), z0);
    mesh.V.emplace_back(cs.x(), cs.y(), z1);
  }
  const int bottom = static_cast<int>(mesh.V.size());
  mesh.V.emplace_back(0, 0, z0);
  mesh.V.emplace_back(0, 0, z1);
  const int top = bottom + 1;
  for (int j = 0; j < sides; ++j) {
    const int a0 = 2 * j, a1 = 2 * j + 1, b0 = 2 * ((j + 1) % sides), b1 = b0 + 1;
    mesh.F.push_back({a0, b0, b1});
    mesh.F.push_back({a0, b1, a1});
    mesh.F.push_back({bottom, b0, a0});
    mesh.F.push_back({top, a1, b1});
  }
  return mesh;
}

// A decimal dimension scaled to metres, written as the decimal it is (0.05 * 0.45 is
// 0.022500000000000003 in binary; the patch says 0.0225).
double Metres(double s, double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.12g", s * x);
  return std::strtod(buffer, nullptr);
}

Mesh Scaled(Mesh mesh, double s) {
  for (Vec3& v : mesh.V) v *= s;
  return mesh;
}

// The plane patch whose plane holds all three vertices of `f`, faces the same way and whose
// polygon holds its centroid; -1 when none does.
int PlanePatchOf(const Mesh& mesh, const Face& f, const std::vector<Patch>& patches) {
  const Vec3 n = FaceNormal(mesh, f).normalized();
  const Vec3 centroid = (mesh.V[f[0]] + mesh.V[f[1]] + mesh.V[f[2]]) / 3.0;
  for (size_t id = 0; id < patches.size(); ++id) {
    const Patch& p = patches[id];
    if (p.kind != Patch::Kind::kPlane || n.dot(p.normal) < 1.0 - 1e-9) continue;
    if (p.Distance(mesh.V[f[0]]) > kOnSurface || p.Distance(mesh.V[f[1]]) > kOnSurface ||
        p.Distance(mesh.V[f[2]]) > kOnSurface) {
      continue;
    }
    if (InsidePolygon(p, centroid)) return static_cast<int>(id);
  }
  return -1;
}

std::vector<int> AssignPlanePatches(const Mesh& mesh, const std::vector<Patch>& patches,
                                    const std::string& name) {
  std::vector<int> face_patch;
  for (size_t i = 0; i < mesh.F.size(); ++i) {
    const int id = PlanePatchOf(mesh, mesh.F[i], patches);
    if (id < 0) throw InputError(name + ": face " + std::to_string(i) + " lies on no patch");
    face_patch.push_back(id);
  }
  return face_patch;
}

void CheckCount(const Mesh& mesh, size_t expected, const std::string& name) {
  if (mesh.F.size() != expected) {
    throw InputError(name + ": " + std::to_string(mesh.F.size()) + " triangles, expected " +
                     std::to_string(expected));
  }
}

// ---------------------------------------------------------------------------------------------
// The five objects.

DatasetFiles Cube() {
  const Vec3 lo = Vec3::Constant(-kCubeSide / 2), hi = Vec3::Constant(kCubeSide / 2);
  Mesh mesh = Box(lo, hi);
  const std::vector<Patch> patches = BoxPatches(lo, hi);
  std::vector<int> face_patch = AssignPlanePatches(mesh, patches, "cube");
  SortByPatch(&mesh, &face_patch);
  CheckCount(mesh, 12, "cube");
  CheckOrientation(mesh, "cube", true);
  return {"cube", OffText(mesh),
          PatchesText("cube", patches, face_patch,
                      "A cube of side " + Num(kCubeSide) + " m centred at the origin.")};
}

DatasetFiles Sphere() {
  Mesh mesh = UvSphere(Vec3::Zero(), kSphereRadius, 32, 16);
  CheckCount(mesh, 960, "sphere");
  CheckOrientation(mesh, "sphere", true);
  Patch sphere;
  sphere.kind = Patch::Kind::kSphere;
  sphere.name = "sphere";
  sphere.radius = kSphereRadius;
  sphere.extra_json = ", \"segments\": 32, \"rings\": 16";
  return {"sphere", OffText(mesh),
          PatchesText("sphere", {sphere}, std::vector<int>(mesh.F.size(), 0),
                      "A UV sphere of radius " + Num(kSphereRadius) +
                          " m centred at the origin: 32 segments, 16 rings, polar rows as fans; "
                          "its vertices lie on the sphere.")};
}

DatasetFiles CShape() {
  // A C in the x-z plane, extruded along y: a spine along x = 0 and two bars towards +x.
  const double width = 0.08, height = 0.10, thickness = 0.025, depth = 0.04;
  const std::vector<Mesh> parts = {
      Box(Vec3(0, 0, height - thickness), Vec3(width, depth, height)),  // top bar
      Box(Vec3(0, 0, 0), Vec3(thickness, depth, height)),               // spine
      Box(Vec3(0, 0, 0), Vec3(width, depth, thickness))};               // bottom bar
  Mesh mesh = Compact(Union(parts, "c_shape"));
  const double w = width, h = height, t = thickness, d = depth;
  auto outline = [&](double y) {
    return std::vector<Vec3>{{0, y, 0},     {w, y, 0},     {w, y, t}, {t, y, t},
                             {t, y, h - t}, {w, y, h - t}, {w, y, h}, {0, y, h}};
  };
  auto rect_x = [&](double x, double z0, double z1) {
    return std::vector<Vec3>{{x, 0, z0}, {x, d, z0}, {x, d, z1}, {x, 0, z1}};
  };
  auto rect_z = [&](double z, double x0, double x1) {
    return std::vector<Vec3>{{x0, 0, z}, {x1, 0, z}, {x1, d, z}, {x0, d, z}};
  };
  const std::vector<Patch> patches = {
      PlanePatch("back (y = 0)", -Vec3::UnitY(), outline(0)),
      PlanePatch("front (y = depth)", Vec3::UnitY(), outline(d)),
      PlanePatch("spine outside (x = 0)", -Vec3::UnitX(), rect_x(0, 0, h)),
      PlanePatch("spine inside (x = thickness)", Vec3::UnitX(), rect_x(t, t, h - t)),
      PlanePatch("bottom bar end (x = width)", Vec3::UnitX(), rect_x(w, 0, t)),
      PlanePatch("top bar end (x = width)", Vec3::UnitX(), rect_x(w, h - t, h)),
      PlanePatch("bottom (z = 0)", -Vec3::UnitZ(), rect_z(0, 0, w)),
      PlanePatch("bottom bar top (z = thickness)", Vec3::UnitZ(), rect_z(t, t, w)),
      PlanePatch("top bar underside (z = height - thickness)", -Vec3::UnitZ(), rect_z(h - t, t, w)),
      PlanePatch("top (z = height)", Vec3::UnitZ(), rect_z(h, 0, w))};
  std::vector<int> face_patch = AssignPlanePatches(mesh, patches, "c_shape");
  SortByPatch(&mesh, &face_patch);
  CheckCount(mesh, 96, "c_shape");
  CheckOrientation(mesh, "c_shape", true);
  return {"c_shape", OffText(mesh),
          PatchesText("c_shape", patches, face_patch,
                      "CGAL union of three boxes (top bar, spine, bottom bar): width " + Num(w) +
                          " m, height " + Num(h) + " m, bar thickness " + Num(t) + " m, depth " +
                          Num(d) + " m.")};
}

DatasetFiles Joystick() {
  // Construction units (the base is [-1, 1]^2 x [0, 1]), scaled to metres at the end.
  const double stick_radius = 0.45, stick_z0 = 0.5, stick_z1 = 2.6;
  const double knob_radius = 0.6, knob_z = 2.8;
  const int stick_sides = 28;
  // The prism is turned by a third of a side so that none of its edges lies in a plane of a
  // sphere meridian or of the base's top diagonal: in those degenerate positions the rounded
  // intersection points coincide and the union has 1126 or 1130 triangles, with slivers.
  const double stick_phase = 1.0 / 3.0;
  const std::vector<Mesh> parts = {
      Box(Vec3(-1, -1, 0), Vec3(1, 1, 1)),
      Cylinder(stick_radius, stick_z0, stick_z1, stick_sides, stick_phase),
      UvSphere(Vec3(0, 0, knob_z), knob_radius, 32, 16)};
  const Mesh united = Compact(Union(parts, "joystick"));

  // Which part each face came from: the part one of whose triangles has a plane holding it.
  auto on_part = [&](const Face& f, const Mesh& part) {
    for (const Face& g : part.F) {
      const Vec3 m = FaceNormal(part, g).normalized();
      bool all = true;
      for (int k = 0; k < 3 && all; ++k) {
        all = std::abs((united.V[f[k]] - part.V[g[0]]).dot(m)) < 1e-9;
      }
      if (all) return true;
    }
    return false;
  };

  const double s = kJoystickScale;
  Mesh mesh = Scaled(united, s);
  std::vector<Patch> patches = BoxPatches(Vec3(-s, -s, 0), Vec3(s, s, s));
  const double visible_z0 = 1.0;  // the top of the base
  const double meet_z = knob_z - std::sqrt(knob_radius * knob_radius - stick_radius * stick_radius);
  patches[5].extra_json =
      ", \"holes\": [{\"kind\": \"circle\", \"center\": " + Vec(Vec3(0, 0, s)) +
      ", \"radius\": " + Num(Metres(s, stick_radius)) +
      ", \"note\": \"the stick's footprint; the polygon is the outer boundary\"}]";
  Patch stick;
  stick.kind = Patch::Kind::kCylinder;
  stick.name = "stick";
  stick.axis_point = Vec3(0, 0, Metres(s, stick_z0));
  stick.axis = Vec3::UnitZ();
  stick.radius = Metres(s, stick_radius);
  stick.h0 = Metres(s, visible_z0 - stick_z0);
  stick.h1 = s * (meet_z - stick_z0);
  stick.extra_json = ", \"angle_range\": [0, " + Num(2 * kPi) +
                     "], \"angle_zero\": [1, 0, 0], \"solid_height_range\": [0, " +
                     Num(Metres(s, stick_z1 - stick_z0)) +
                     "], \"sides\": " + std::to_string(stick_sides) +
                     ", \"first_side_angle\": " + Num(2 * kPi * stick_phase / stick_sides) +
                     ", \"note\": \"height_range is the visible part: from the top of the base "
                     "to the knob\"";
  patches.push_back(stick);
  Patch knob;
  knob.kind = Patch::Kind::kSphere;
  knob.name = "knob";
  knob.center = Vec3(0, 0, Metres(s, knob_z));
  knob.radius = Metres(s, knob_radius);
  const double polar_max = kPi - std::asin(stick_radius / knob_radius);
  knob.extra_json = ", \"polar_range\": [0, " + Num(polar_max) + "], \"azimuth_range\": [0, " +
                    Num(2 * kPi) +
                    "], \"segments\": 32, \"rings\": 16, \"note\": \"polar angle from +z: the "
                    "part outside the stick\"";
  patches.push_back(knob);
  const int kStick = 6, kKnob = 7;

  std::vector<int> face_patch;
  for (size_t i = 0; i < mesh.F.size(); ++i) {
    const Face& f = mesh.F[i];
    const bool box = on_part(united.F[i], parts[0]);
    const bool cylinder = on_part(united.F[i], parts[1]);
    const bool sphere = on_part(united.F[i], parts[2]);
    if (box + cylinder + sphere != 1) {
      throw InputError("joystick: face " + std::to_string(i) + " lies on " +
                       std::to_string(box + cylinder + sphere) + " parts");
    }
    int id = box ? PlanePatchOf(mesh, f, patches) : cylinder ? kStick : kKnob;
    if (id < 0) throw InputError("joystick: face " + std::to_string(i) + " lies on no side");
    face_patch.push_back(id);
  }

  // The union's vertices lie on the facets of the stick's prism and the knob's UV sphere; move
  // each onto the analytic surfaces of the patches around it (on the intersection curve where
  // two meet), so every vertex is on each of its faces' patches. The moves are below the
  // facets' sagitta (about 0.7% of the radius).
  std::vector<std::set<int>> around(mesh.V.size());
  for (size_t i = 0; i < mesh.F.size(); ++i) {
    for (int v : mesh.F[i]) around[v].insert(face_patch[i]);
  }
  const std::vector<Vec3> before = mesh.V;
  for (size_t v = 0; v < mesh.V.size(); ++v) {
    Vec3 p = mesh.V[v];
    const bool on_stick = around[v].count(kStick), on_knob = around[v].count(kKnob);
    for (int id : around[v]) {
      if (patches[id].kind == Patch::Kind::kPlane) {
        const Patch& plane = patches[id];
        p -= (p - plane.point).dot(plane.normal) * plane.normal;
      }
    }
    if (on_stick || on_knob) {
      const Eigen::Vector2d xy(p.x(), p.y());
      if (on_stick) {
        const Eigen::Vector2d r = xy.normalized() * stick.radius;
        p.x() = r.x();
        p.y() = r.y();
        if (on_knob) p.z() = stick.axis_point.z() + stick.h1;
      } else {
        p = knob.center + (p - knob.center).normalized() * knob.radius;
      }
    }
    mesh.V[v] = p;
  }
  for (size_t i = 0; i < mesh.F.size(); ++i) {
    const Face& f = mesh.F[i];
    const Vec3 a = FaceNormal(mesh, f);
    const Vec3 b = (before[f[1]] - before[f[0]]).cross(before[f[2]] - before[f[0]]);
    if (a.dot(b) <= 0.5 * a.norm() * b.norm()) {
      throw InputError("joystick: face " + std::to_string(i) +
                       " turns over when its vertices are "
                       "moved onto the patches");
    }
  }
  SortByPatch(&mesh, &face_patch);
  CheckCount(mesh, 1134, "joystick");
  CheckOrientation(mesh, "joystick", true);
  return {"joystick", OffText(mesh),
          PatchesText(
              "joystick", patches, face_patch,
              "CGAL union of a box [-1, 1]^2 x [0, 1], a 28-sided prism (radius 0.45, z from 0.5 "
              "to 2.6, its first side at a third of a side's angle) and a 32 x 16 UV sphere "
              "(radius 0.6, centre z = 2.8), scaled by " +
                  Num(s) +
                  " to metres; the union's vertices were then moved onto the analytic box "
                  "planes, cylinder and sphere of the faces around them.")};
}

// Newell's teapot: 32 bicubic Bezier patches at 4 x 4 segments each.
DatasetFiles Teapot(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the teapot data");
  nlohmann::json data;
  try {
    in >> data;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  std::vector<Vec3> control;
  std::vector<std::array<int, 16>> patch_indices;
  std::vector<std::string> groups;
  try {
    for (const auto& p : data.at("vertices")) {
      control.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    }
    for (const auto& patch : data.at("patches")) {
      std::array<int, 16> indices;
      if (patch.size() != 16) throw InputError(path + ": a patch without 16 control points");
      for (int k = 0; k < 16; ++k) {
        indices[k] = patch.at(k).get<int>();
        if (indices[k] < 0 || indices[k] >= static_cast<int>(control.size())) {
          throw InputError(path + ": control point index " + std::to_string(indices[k]) +
                           " out of range");
        }
      }
      patch_indices.push_back(indices);
    }
    for (const auto& g : data.at("patch_groups")) groups.push_back(g.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed teapot data: " + e.what());
  }
  if (patch_indices.size() != 32 || groups.size() != 32) {
    throw InputError(path + ": expected 32 patches and 32 patch groups");
  }

  auto bernstein = [](double t) {
    const double s = 1.0 - t;
    return std::array<double, 4>{s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  };
  auto evaluate = [&](const std::array<Vec3, 16>& P, double u, double v) {
    const auto bu = bernstein(u), bv = bernstein(v);
    Vec3 p = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) p += bu[i] * bv[j] * P[i * 4 + j];
    }
    return p;
  };

  constexpr int kSegments = 4;
  std::vector<Patch> patches;
  Mesh soup;
  std::vector<int> soup_patch;
  std::map<std::string, int> group_count;
  for (size_t k = 0; k < patch_indices.size(); ++k) {
    Patch patch;
    patch.kind = Patch::Kind::kBezier;
    patch.name = groups[k] + " " + std::to_string(group_count[groups[k]]++);
    for (int i = 0; i < 16; ++i) patch.control[i] = kTeapotScale * control[patch_indices[k][i]];
    // Outward at the patch's centre: away from the z axis for the rim and body, down for the
    // bottom, up and away from the axis for the lid; the handle and spout are tubes symmetric
    // about y = 0, so there the normal's y has the sign of the point's y.
    const double h = 1e-6;
    const Vec3 c = evaluate(patch.control, 0.5, 0.5);
    const Vec3 du = evaluate(patch.control, 0.5 + h, 0.5) - evaluate(patch.control, 0.5 - h, 0.5);
    const Vec3 dv = evaluate(patch.control, 0.5, 0.5 + h) - evaluate(patch.control, 0.5, 0.5 - h);
    const Vec3 n = du.cross(dv);
    double outward;
    if (groups[k] == "bottom") {
      outward = -n.z();
    } else if (groups[k] == "handle" || groups[k] == "spout") {
      outward = n.y() * c.y();
    } else {
      outward = n.dot(Vec3(c.x(), c.y(), 0.0));
    }
    patch.orientation = outward > 0 ? 1 : -1;
    const int base = static_cast<int>(soup.V.size());
    for (int i = 0; i <= kSegments; ++i) {
      for (int j = 0; j <= kSegments; ++j) {
        soup.V.push_back(evaluate(patch.control, double(i) / kSegments, double(j) / kSegments));
      }
    }
    auto at = [&](int i, int j) { return base + i * (kSegments + 1) + j; };
    for (int i = 0; i < kSegments; ++i) {
      for (int j = 0; j < kSegments; ++j) {
        const int a = at(i, j), b = at(i + 1, j), c2 = at(i + 1, j + 1), d = at(i, j + 1);
        Face t1{a, b, c2}, t2{a, c2, d};
        if (patch.orientation < 0) {
          std::swap(t1[1], t1[2]);
          std::swap(t2[1], t2[2]);
        }
        soup.F.push_back(t1);
        soup.F.push_back(t2);
        soup_patch.push_back(static_cast<int>(k));
        soup_patch.push_back(static_cast<int>(k));
      }
    }
    patches.push_back(patch);
  }

  // Merge coincident vertices (patch seams and poles), the first occurrence representing.
  std::vector<int> representative(soup.V.size());
  std::vector<int> kept;
  for (size_t i = 0; i < soup.V.size(); ++i) {
    representative[i] = static_cast<int>(i);
    for (int j : kept) {
      if ((soup.V[i] - soup.V[j]).norm() < kMergeDistance) {
        representative[i] = j;
        break;
      }
    }
    if (representative[i] == static_cast<int>(i)) kept.push_back(static_cast<int>(i));
  }
  Mesh mesh;
  mesh.V = soup.V;
  std::vector<int> face_patch;
  for (size_t i = 0; i < soup.F.size(); ++i) {
    Face f;
    for (int k = 0; k < 3; ++k) f[k] = representative[soup.F[i][k]];
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;  // collapsed at a pole
    if (FaceNormal(mesh, f).norm() == 0.0) {
      throw InputError("teapot: face " + std::to_string(i) + " has zero area");
    }
    mesh.F.push_back(f);
    face_patch.push_back(soup_patch[i]);
  }
  mesh = Compact(mesh);
  CheckCount(mesh, 992, "teapot");
  CheckOrientation(mesh, "teapot", false);
  return {
      "teapot", OffText(mesh),
      PatchesText("teapot", patches, face_patch,
                  "Newell's teapot (datasets/newell_teapot.json) scaled by " + Num(kTeapotScale) +
                      " to metres: 32 bicubic Bezier patches at 4 x 4 segments, vertices "
                      "within 1e-12 m merged, the triangles collapsed at the lid and bottom "
                      "poles dropped. Open, several components.")};
}

}  // namespace

std::vector<std::string> DatasetNames() {
  return {"joystick", "c_shape", "teapot", "cube", "sphere"};
}

std::string DefaultTeapotPath() {
  return std::string(TRIGRASP_DATASETS_DIR) + "/newell_teapot.json";
}

std::vector<DatasetFiles> BuildDatasets(const std::string& teapot_json) {
  return {Joystick(), CShape(), Teapot(teapot_json), Cube(), Sphere()};
}

void WriteDatasets(const std::vector<DatasetFiles>& files, const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw InputError(out_dir + ": cannot create the folder: " + error.message());
  for (const DatasetFiles& f : files) {
    WriteFileAtomically(out_dir + "/" + f.name + ".off", f.off);
    WriteFileAtomically(out_dir + "/" + f.name + ".patches.json", f.patches_json);
  }
}

}  // namespace trigrasp::datasets

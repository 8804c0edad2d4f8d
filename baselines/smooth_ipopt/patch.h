#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "trigrasp/random.h"

namespace trigrasp::smooth {

enum class PatchKind { kPlane, kCylinder, kSphere, kBezier };

const char* PatchKindName(PatchKind kind);  // "plane", "cylinder", "sphere", "bezier"

// A disc cut out of a plane patch's polygon, in the plane's (u, v).
struct CircleHole {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// A linear constraint a . (u, v) <= b on a patch's parameters.
struct LinearConstraint {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  double b = 0.0;
};

// One analytic surface patch of an object: a point P(u, v) and an outward unit normal N(u, v)
// over a parameter domain. The parameters of each kind:
//   plane     (u, v) = coordinates in the plane's frame: P = point + u t1 + v t2, t1 x t2 = normal;
//             domain = the polygon (ccw seen from outside, so ccw in (u, v)). A convex polygon
//             is its bounding box plus one linear constraint per edge; a non-convex one is its
//             bounding box, and points outside the polygon are clamped to its nearest point
//             (so a contact never leaves the polygon; see Clamp). Circular holes ("holes":
//             [{"kind": "circle", "center", "radius"}], e.g. where a stick stands on a face) are
//             cut out of the domain: Clamp moves a point inside a hole to the hole's rim, Contains
//             and Sample exclude them.
//   cylinder  (u, v) = (angle, height): P = axis_point + v a + radius (cos u e1 + sin u e2), with
//             e1 the unit part of the world x axis normal to a (y when a is along x) and
//             e2 = a x e1 (for an axis along z: the angle from +x towards +y, the generator's
//             "angle_zero" [1, 0, 0]); N is radial outward. Height v in height_range, measured
//             along a from axis_point. The angle is in angle_range when that is shorter than a
//             full turn, else unbounded (periodic: a full-turn range such as [0, 2 pi] has no
//             seam a contact could not cross).
//   sphere    (u, v) = (polar angle from +z, azimuth from +x towards +y):
//             P = center + radius (sin u cos v, sin u sin v, cos u); polar angle in polar_range
//             ([0, pi] by default; "theta_range" is read as a synonym); azimuth in azimuth_range
//             when that is shorter than a full turn, else unbounded (periodic).
//   bezier    (u, v) in [0, 1]^2: P = sum_ij B_i(u) B_j(v) P[4 i + j] (cubic Bernstein B);
//             N = orientation * (dP/du x dP/dv) / |...|.
struct Patch {
  int id = -1;
  PatchKind kind = PatchKind::kPlane;
  std::string name;

  // plane
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d t2 = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector2d> polygon;  // in (u, v), ccw
  bool convex = true;
  std::vector<CircleHole> holes;  // in (u, v)
  // cylinder
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_direction = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
  // cylinder and sphere
  double radius = 0.0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // bezier
  std::array<Eigen::Vector3d, 16> control_points{};
  int orientation = 1;

  // The parameter box: lower(k) <= (u, v)(k) <= upper(k); +-infinity where a parameter is
  // periodic and unbounded.
  Eigen::Vector2d lower = Eigen::Vector2d::Zero();
  Eigen::Vector2d upper = Eigen::Vector2d::Ones();
  // Linear constraints of a convex polygon's edges (empty for other kinds).
  std::vector<LinearConstraint> constraints;
  // A typical length of each parameter's range (finite differences and sampling of periodic
  // parameters use it).
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();

  Eigen::Vector3d Point(const Eigen::Vector2d& uv) const;
  Eigen::Vector3d Normal(const Eigen::Vector2d& uv) const;
  // The point of the domain nearest to uv in parameter space: the box clamp, and for a plane the
  // nearest point of the polygon.
  Eigen::Vector2d Clamp(const Eigen::Vector2d& uv) const;
  // Whether uv is in the domain up to tol (in parameter units).
  bool Contains(const Eigen::Vector2d& uv, double tol = 1e-9) const;
  // A random parameter pair in the domain: uniform in the polygon (plane), uniform in area
  // (sphere, cylinder), uniform in [0, 1]^2 (bezier).
  Eigen::Vector2d Sample(Rng& rng) const;

  // Fills t1/t2, e1/e2, bounds, constraints, convexity and scale from the defining fields;
  // throws InputError (naming the patch) for a degenerate definition.
  void Finish();
};

// An object's patches and the patch of each face of its mesh.
struct PatchSet {
  std::string object;
  std::string units;  // the file's "units" (its lengths' unit, as the mesh's), "" when not given
  std::vector<Patch> patches;
  std::vector<int> face_patch;  // patch id per face of the mesh file, in file order

  // The index into `patches` of the patch with this id; throws InputError when there is none.
  int IndexOf(int id) const;
  const Patch& ById(int id) const { return patches[IndexOf(id)]; }
};

// Reads NAME.patches.json (format in datasets/meshes). Throws InputError "PATH: reason" for a
// missing file, a JSON error, an unknown kind or a malformed or degenerate patch.
PatchSet LoadPatches(const std::string& path);
// The same from the text of a patches file; `origin` names it in error messages.
PatchSet ParsePatches(const std::string& text, const std::string& origin);

// The patches of the same object with every length multiplied by `scale` > 0 (a mesh read in
// millimetres and scaled to metres takes its patch file with it): points, radii, plane polygons and
// holes, cylinder heights and Bezier control points; angles, normals and face_patch stay.
void ScalePatches(double scale, PatchSet* patches);

// The default patches file beside a mesh: DIR/NAME.patches.json for DIR/NAME.EXT.
std::string DefaultPatchPath(const std::string& mesh_path);

}  // namespace trigrasp::smooth

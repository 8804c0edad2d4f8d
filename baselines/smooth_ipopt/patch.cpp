// The four analytic patch kinds (plane, cylinder, sphere, bicubic Bezier): evaluation, derivatives
// and parsing. Longer than one room: one short section per kind, each readable alone.
#include "smooth_ipopt/patch.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "smooth_ipopt/patch_point.h"
#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp::smooth {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
// A polygon vertex may lie this far (relative to the polygon's size) off its plane.
constexpr double kPlaneTolerance = 1e-6;
// An angle range this close to a full turn (or longer) is the whole circle: periodic.
constexpr double kFullTurnTolerance = 1e-9;

bool IsFullTurn(const Eigen::Vector2d& range) {
  return range[1] - range[0] >= 2.0 * kPi - kFullTurnTolerance;
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double SignedArea(const std::vector<Eigen::Vector2d>& poly) {
  double area = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) area += Cross2(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * area;
}

bool InsidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x) inside = !inside;
    }
  }
  return inside;
}

Eigen::Vector2d NearestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

// Unit vector normal to `axis`: the world x axis made orthogonal, or y when axis is along x.
Eigen::Vector3d PerpendicularFrame(const Eigen::Vector3d& axis) {
  Eigen::Vector3d e = Eigen::Vector3d::UnitX() - axis.x() * axis;
  if (e.norm() < 1e-6) e = Eigen::Vector3d::UnitY() - axis.y() * axis;
  return e.normalized();
}

Eigen::Vector3d ReadVector(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw InputError(where + ": missing \"" + key + "\"");
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != 3)
    throw InputError(where + ": \"" + key + "\" is not [x, y, z]");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) throw InputError(where + ": \"" + key + "\" is not [x, y, z]");
    out[k] = v[k].get<double>();
  }
  if (!out.allFinite()) throw InputError(where + ": \"" + key + "\" is not finite");
  return out;
}

double ReadNumber(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_number()) {
    throw InputError(where + ": missing or non-numeric \"" + key + "\"");
  }
  const double x = j.at(key).get<double>();
  if (!std::isfinite(x)) throw InputError(where + ": \"" + key + "\" is not finite");
  return x;
}

bool ReadRange(const nlohmann::json& j, const char* key, const std::string& where,
               Eigen::Vector2d* out) {
  if (!j.contains(key)) return false;
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    throw InputError(where + ": \"" + key + "\" is not [low, high]");
  }
  *out = Eigen::Vector2d(v[0].get<double>(), v[1].get<double>());
  if (!out->allFinite() || !((*out)[0] < (*out)[1])) {
    throw InputError(where + ": \"" + key + "\" is not an increasing finite range");
  }
  return true;
}

Patch ParsePatch(const nlohmann::json& j, const std::string& origin, size_t index) {
  std::string where = origin + ": patch " + std::to_string(index);
  if (!j.is_object()) throw InputError(where + ": not an object");
  Patch patch;
  if (!j.contains("id") || !j.at("id").is_number_integer()) {
    throw InputError(where + ": missing integer \"id\"");
  }
  patch.id = j.at("id").get<int>();
  where = origin + ": patch " + std::to_string(patch.id);
  if (j.contains("name") && j.at("name").is_string()) patch.name = j.at("name").get<std::string>();
  const std::string kind = j.value("kind", std::string());
  if (kind == "plane") {
    patch.kind = PatchKind::kPlane;
    patch.point = ReadVector(j, "point", where);
    patch.normal = ReadVector(j, "normal", where);
    if (!j.contains("polygon") || !j.at("polygon").is_array() || j.at("polygon").size() < 3) {
      throw InputError(where + ": \"polygon\" needs at least 3 points");
    }
    std::vector<Eigen::Vector3d> poly3;
    for (const auto& q : j.at("polygon")) {
      nlohmann::json wrapped = {{"q", q}};
      poly3.push_back(ReadVector(wrapped, "q", where + " polygon"));
    }
    if (patch.normal.norm() < 1e-12) throw InputError(where + ": zero normal");
    patch.normal.normalize();
    // The frame's first axis follows the polygon's first edge.
    Eigen::Vector3d t1 = poly3[1] - poly3[0];
    t1 -= t1.dot(patch.normal) * patch.normal;
    if (t1.norm() < 1e-12) t1 = PerpendicularFrame(patch.normal);
    patch.t1 = t1.normalized();
    patch.t2 = patch.normal.cross(patch.t1);
    double size = 0.0;
    for (const auto& q : poly3) size = std::max(size, (q - poly3[0]).norm());
    for (const auto& q : poly3) {
      const Eigen::Vector3d d = q - patch.point;
      if (std::abs(d.dot(patch.normal)) > kPlaneTolerance * std::max(size, 1e-12) + 1e-12) {
        throw InputError(where + ": polygon vertex off the plane by " +
                         std::to_string(d.dot(patch.normal)));
      }
      patch.polygon.emplace_back(d.dot(patch.t1), d.dot(patch.t2));
    }
    if (j.contains("holes")) {
      if (!j.at("holes").is_array()) throw InputError(where + ": \"holes\" is not an array");
      for (const auto& h : j.at("holes")) {
        const std::string hole_where = where + " hole";
        if (!h.is_object() || h.value("kind", std::string()) != "circle") {
          throw InputError(hole_where + ": only {\"kind\": \"circle\", ...} holes are known");
        }
        const Eigen::Vector3d c = ReadVector(h, "center", hole_where);
        const double r = ReadNumber(h, "radius", hole_where);
        if (!(r > 0.0)) throw InputError(hole_where + ": radius must be positive");
        const Eigen::Vector3d d = c - patch.point;
        if (std::abs(d.dot(patch.normal)) > kPlaneTolerance * std::max(size, 1e-12) + 1e-12) {
          throw InputError(hole_where + ": center off the plane by " +
                           std::to_string(d.dot(patch.normal)));
        }
        patch.holes.push_back({Eigen::Vector2d(d.dot(patch.t1), d.dot(patch.t2)), r});
      }
    }
  } else if (kind == "cylinder") {
    patch.kind = PatchKind::kCylinder;
    patch.axis_point = ReadVector(j, "axis_point", where);
    patch.axis_direction = ReadVector(j, "axis_direction", where);
    patch.radius = ReadNumber(j, "radius", where);
    Eigen::Vector2d h;
    if (!ReadRange(j, "height_range", where, &h)) {
      throw InputError(where + ": missing \"height_range\"");
    }
    Eigen::Vector2d a(-kInf, kInf);
    if (ReadRange(j, "angle_range", where, &a) && IsFullTurn(a)) a = Eigen::Vector2d(-kInf, kInf);
    patch.lower = Eigen::Vector2d(a[0], h[0]);
    patch.upper = Eigen::Vector2d(a[1], h[1]);
  } else if (kind == "sphere") {
    patch.kind = PatchKind::kSphere;
    patch.center = ReadVector(j, "center", where);
    patch.radius = ReadNumber(j, "radius", where);
    Eigen::Vector2d polar(0.0, kPi);
    if (!ReadRange(j, "polar_range", where, &polar)) ReadRange(j, "theta_range", where, &polar);
    Eigen::Vector2d azimuth(-kInf, kInf);
    if (ReadRange(j, "azimuth_range", where, &azimuth) && IsFullTurn(azimuth)) {
      azimuth = Eigen::Vector2d(-kInf, kInf);
    }
    patch.lower = Eigen::Vector2d(polar[0], azimuth[0]);
    patch.upper = Eigen::Vector2d(polar[1], azimuth[1]);
  } else if (kind == "bezier") {
    patch.kind = PatchKind::kBezier;
    if (!j.contains("control_points") || !j.at("control_points").is_array() ||
        j.at("control_points").size() != 16) {
      throw InputError(where + ": \"control_points\" needs 16 points");
    }
    for (int i = 0; i < 16; ++i) {
      nlohmann::json wrapped = {{"q", j.at("control_points")[i]}};
      patch.control_points[i] = ReadVector(wrapped, "q", where + " control_points");
    }
    patch.orientation = j.value("orientation", 1);
    if (patch.orientation != 1 && patch.orientation != -1) {
      throw InputError(where + ": \"orientation\" must be +1 or -1");
    }
  } else {
    throw InputError(where + ": unknown kind '" + kind + "' (plane, cylinder, sphere, bezier)");
  }
  patch.Finish();
  return patch;
}

}  // namespace

void ScalePatches(double scale, PatchSet* patches) {
  TRIGRASP_CHECK(scale > 0.0, "a patch scale that is not positive");
  for (Patch& p : patches->patches) {
    switch (p.kind) {
      case PatchKind::kPlane:
        p.point *= scale;
        for (Eigen::Vector2d& q : p.polygon) q *= scale;
        for (CircleHole& h : p.holes) {
          h.center *= scale;
          h.radius *= scale;
        }
        break;
      case PatchKind::kCylinder:
        p.axis_point *= scale;
        p.radius *= scale;
        p.lower[1] *= scale;  // the height range; the angle's stays
        p.upper[1] *= scale;
        break;
      case PatchKind::kSphere:
        p.center *= scale;
        p.radius *= scale;
        break;
      case PatchKind::kBezier:
        for (Eigen::Vector3d& q : p.control_points) q *= scale;
        break;
    }
    p.Finish();  // the bounds, constraints and parameter scales of the scaled definition
  }
}

const char* PatchKindName(PatchKind kind) {
  switch (kind) {
    case PatchKind::kPlane:
      return "plane";
    case PatchKind::kCylinder:
      return "cylinder";
    case PatchKind::kSphere:
      return "sphere";
    case PatchKind::kBezier:
      return "bezier";
  }
  return "?";
}

void Patch::Finish() {
  const std::string where = "patch " + std::to_string(id);
  switch (kind) {
    case PatchKind::kPlane: {
      if (polygon.size() < 3) throw InputError(where + ": polygon needs at least 3 points");
      double area = SignedArea(polygon);
      if (area < 0.0) {
        std::reverse(polygon.begin(), polygon.end());
        area = -area;
      }
      lower = upper = polygon[0];
      for (const auto& q : polygon) {
        lower = lower.cwiseMin(q);
        upper = upper.cwiseMax(q);
      }
      const double size = (upper - lower).maxCoeff();
      if (!(area > 1e-12 * size * size) || !(size > 0.0)) {
        throw InputError(where + ": polygon has zero area");
      }
      scale = (upper - lower).cwiseMax(1e-3 * size);
      convex = true;
      const size_t m = polygon.size();
      for (size_t i = 0; i < m; ++i) {
        const Eigen::Vector2d e0 = polygon[(i + 1) % m] - polygon[i];
        const Eigen::Vector2d e1 = polygon[(i + 2) % m] - polygon[(i + 1) % m];
        if (Cross2(e0, e1) < -1e-12 * size * size) convex = false;
      }
      constraints.clear();
      if (convex) {
        for (size_t i = 0; i < m; ++i) {
          const Eigen::Vector2d d = polygon[(i + 1) % m] - polygon[i];
          if (d.norm() <= 1e-14 * size) continue;
          LinearConstraint c;
          c.a = Eigen::Vector2d(d.y(), -d.x()).normalized();
          c.b = c.a.dot(polygon[i]);
          constraints.push_back(c);
        }
      }
      break;
    }
    case PatchKind::kCylinder: {
      if (!(radius > 0.0)) throw InputError(where + ": radius must be positive");
      if (axis_direction.norm() < 1e-12) throw InputError(where + ": zero axis_direction");
      axis_direction.normalize();
      e1 = PerpendicularFrame(axis_direction);
      e2 = axis_direction.cross(e1);
      const double angle = std::isfinite(lower[0]) ? upper[0] - lower[0] : 2.0 * kPi;
      scale = Eigen::Vector2d(angle, upper[1] - lower[1]);
      break;
    }
    case PatchKind::kSphere: {
      if (!(radius > 0.0)) throw InputError(where + ": radius must be positive");
      lower[0] = std::max(lower[0], 0.0);
      upper[0] = std::min(upper[0], kPi);
      if (!(lower[0] < upper[0])) throw InputError(where + ": empty polar range");
      scale = Eigen::Vector2d(upper[0] - lower[0],
                              std::isfinite(lower[1]) ? upper[1] - lower[1] : 2.0 * kPi);
      break;
    }
    case PatchKind::kBezier:
      lower = Eigen::Vector2d::Zero();
      upper = Eigen::Vector2d::Ones();
      scale = Eigen::Vector2d::Ones();
      break;
  }
}

Eigen::Vector3d Patch::Point(const Eigen::Vector2d& uv) const {
  Eigen::Vector3d p;
  PatchPoint(*this, uv.data(), p.data());
  return p;
}

Eigen::Vector3d Patch::Normal(const Eigen::Vector2d& uv) const {
  switch (kind) {
    case PatchKind::kPlane:
      return normal;
    case PatchKind::kCylinder:
      return std::cos(uv[0]) * e1 + std::sin(uv[0]) * e2;
    case PatchKind::kSphere:
      return Eigen::Vector3d(std::sin(uv[0]) * std::cos(uv[1]), std::sin(uv[0]) * std::sin(uv[1]),
                             std::cos(uv[0]));
    case PatchKind::kBezier: {
      const double u = uv[0], v = uv[1];
      const double bu[4] = {(1 - u) * (1 - u) * (1 - u), 3 * (1 - u) * (1 - u) * u,
                            3 * (1 - u) * u * u, u * u * u};
      const double bv[4] = {(1 - v) * (1 - v) * (1 - v), 3 * (1 - v) * (1 - v) * v,
                            3 * (1 - v) * v * v, v * v * v};
      const double du[4] = {-3 * (1 - u) * (1 - u), 3 * (1 - u) * (1 - 3 * u), 3 * u * (2 - 3 * u),
                            3 * u * u};
      const double dv[4] = {-3 * (1 - v) * (1 - v), 3 * (1 - v) * (1 - 3 * v), 3 * v * (2 - 3 * v),
                            3 * v * v};
      Eigen::Vector3d pu = Eigen::Vector3d::Zero(), pv = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          pu += du[i] * bv[j] * control_points[4 * i + j];
          pv += bu[i] * dv[j] * control_points[4 * i + j];
        }
      }
      Eigen::Vector3d n = pu.cross(pv);
      const double len = n.norm();
      if (len < 1e-300) return Eigen::Vector3d::Zero();  // a singular corner: no normal
      return orientation * n / len;
    }
  }
  return normal;
}

Eigen::Vector2d Patch::Clamp(const Eigen::Vector2d& uv) const {
  Eigen::Vector2d q = uv.cwiseMax(lower).cwiseMin(upper);
  if (kind != PatchKind::kPlane) return q;
  if (!InsidePolygon(polygon, q)) {
    Eigen::Vector2d best = polygon[0];
    double best_d = kInf;
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d c = NearestOnSegment(polygon[i], polygon[(i + 1) % polygon.size()], uv);
      const double d = (c - uv).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    q = best;
  }
  // A point inside a hole goes to the hole's rim, radially (its centre to the +u side).
  for (const CircleHole& hole : holes) {
    const Eigen::Vector2d d = q - hole.center;
    const double r = d.norm();
    if (r < hole.radius) {
      q = hole.center + hole.radius * (r > 0.0 ? Eigen::Vector2d(d / r) : Eigen::Vector2d::UnitX());
    }
  }
  return q;
}

bool Patch::Contains(const Eigen::Vector2d& uv, double tol) const {
  if (!uv.allFinite()) return false;
  for (int k = 0; k < 2; ++k) {
    if (uv[k] < lower[k] - tol || uv[k] > upper[k] + tol) return false;
  }
  if (kind != PatchKind::kPlane) return true;
  for (const CircleHole& hole : holes) {
    if ((uv - hole.center).norm() < hole.radius - tol) return false;
  }
  return InsidePolygon(polygon, uv) || (Clamp(uv) - uv).norm() <= tol;
}

Eigen::Vector2d Patch::Sample(Rng& rng) const {
  switch (kind) {
    case PatchKind::kPlane:
      for (int attempt = 0; attempt < 100000; ++attempt) {
        const Eigen::Vector2d q(lower[0] + Uniform01(rng) * (upper[0] - lower[0]),
                                lower[1] + Uniform01(rng) * (upper[1] - lower[1]));
        if (!InsidePolygon(polygon, q)) continue;
        bool in_hole = false;
        for (const CircleHole& hole : holes) in_hole |= (q - hole.center).norm() < hole.radius;
        if (!in_hole) return q;
      }
      return Clamp(0.5 * (lower + upper));  // a sliver polygon: unreachable for sane input
    case PatchKind::kCylinder: {
      const double a0 = std::isfinite(lower[0]) ? lower[0] : 0.0;
      const double a1 = std::isfinite(upper[0]) ? upper[0] : 2.0 * kPi;
      return Eigen::Vector2d(a0 + Uniform01(rng) * (a1 - a0),
                             lower[1] + Uniform01(rng) * (upper[1] - lower[1]));
    }
    case PatchKind::kSphere: {
      const double c0 = std::cos(lower[0]), c1 = std::cos(upper[0]);
      const double c = c0 + Uniform01(rng) * (c1 - c0);
      const double a0 = std::isfinite(lower[1]) ? lower[1] : 0.0;
      const double a1 = std::isfinite(upper[1]) ? upper[1] : 2.0 * kPi;
      return Eigen::Vector2d(std::acos(std::clamp(c, -1.0, 1.0)), a0 + Uniform01(rng) * (a1 - a0));
    }
    case PatchKind::kBezier:
      return Eigen::Vector2d(Uniform01(rng), Uniform01(rng));
  }
  return Eigen::Vector2d::Zero();
}

int PatchSet::IndexOf(int id) const {
  for (size_t i = 0; i < patches.size(); ++i) {
    if (patches[i].id == id) return static_cast<int>(i);
  }
  throw InputError("no patch with id " + std::to_string(id) + " in the patches of '" + object +
                   "'");
}

PatchSet ParsePatches(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(origin + ": expected a JSON object");
  PatchSet set;
  set.object = j.value("object", std::string());
  if (j.contains("units")) {
    if (!j.at("units").is_string()) throw InputError(origin + ": \"units\" is not a string");
    set.units = j.at("units").get<std::string>();
  }
  if (!j.contains("patches") || !j.at("patches").is_array() || j.at("patches").empty()) {
    throw InputError(origin + ": missing or empty \"patches\"");
  }
  size_t index = 0;
  for (const auto& p : j.at("patches")) set.patches.push_back(ParsePatch(p, origin, index++));
  for (size_t a = 0; a < set.patches.size(); ++a) {
    for (size_t b = a + 1; b < set.patches.size(); ++b) {
      if (set.patches[a].id == set.patches[b].id) {
        throw InputError(origin + ": duplicate patch id " + std::to_string(set.patches[a].id));
      }
    }
  }
  if (j.contains("face_patch")) {
    if (!j.at("face_patch").is_array()) throw InputError(origin + ": \"face_patch\" not an array");
    for (const auto& f : j.at("face_patch")) {
      if (!f.is_number_integer()) throw InputError(origin + ": \"face_patch\" holds a non-integer");
      const int id = f.get<int>();
      try {
        set.IndexOf(id);
      } catch (const InputError&) {
        throw InputError(origin + ": \"face_patch\" names unknown patch " + std::to_string(id));
      }
      set.face_patch.push_back(id);
    }
  }
  return set;
}

PatchSet LoadPatches(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the patches file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParsePatches(buffer.str(), path);
}

std::string DefaultPatchPath(const std::string& mesh_path) {
  const size_t slash = mesh_path.find_last_of('/');
  const size_t dot = mesh_path.find_last_of('.');
  const std::string stem = (dot != std::string::npos && (slash == std::string::npos || dot > slash))
                               ? mesh_path.substr(0, dot)
                               : mesh_path;
  return stem + ".patches.json";
}

}  // namespace trigrasp::smooth

#include "app/view.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <Eigen/Core>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp::app {
namespace {

// RFC 4648 base64 of raw bytes.
std::string Base64(const void* data, std::size_t size) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t a = p[i], b = i + 1 < size ? p[i + 1] : 0, c = i + 2 < size ? p[i + 2] : 0;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kDigits[(triple >> 18) & 63];
    out += kDigits[(triple >> 12) & 63];
    out += i + 1 < size ? kDigits[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[triple & 63] : '=';
  }
  return out;
}

// Text safe inside <script>: no "</" can close it.
std::string ScriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

Eigen::Vector3d Vec(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    throw InputError(what + ": expected [x, y, z]");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace

nlohmann::json JawBoxesJson(const Eigen::Matrix4d& pose, const JawBoxSizes& s) {
  auto box = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topRightCorner<3, 1>() = centre;
    const Eigen::Matrix4d m = pose * local;
    nlohmann::json matrix = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) matrix.push_back(m(r, c));
    }
    return nlohmann::json{{"size", {size.x(), size.y(), size.z()}}, {"matrix", matrix}};
  };
  const double t = s.finger_thickness;
  nlohmann::json fingers = nlohmann::json::array();
  for (const double side : {-1.0, 1.0}) {
    fingers.push_back(box(Eigen::Vector3d(side * (s.max_width / 2 + t / 2), 0, 0),
                          Eigen::Vector3d(t, s.finger_width, s.finger_depth)));
  }
  nlohmann::json out = {{"fingers", fingers}};
  if (s.palm_width > 0.0) {
    // As JawScene::GripperBoxes: at least the open fingers' span, from half the fingers' depth
    // behind the contacts back by palm_depth.
    const double half = std::max(s.palm_length / 2, s.max_width / 2 + t);
    out["palm"] = box(Eigen::Vector3d(0, 0, -(s.finger_depth / 2 + s.palm_depth / 2)),
                      Eigen::Vector3d(2 * half, s.palm_width, s.palm_depth));
  }
  return out;
}

void AddMeshData(const TriangleMesh& mesh, nlohmann::json* data) {
  std::vector<float> vertices(3 * mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(mesh.vertices()(v, k));
  }
  std::vector<std::uint32_t> faces(3 * mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) faces[3 * f + k] = static_cast<std::uint32_t>(mesh.faces()(f, k));
  }
  (*data)["vertices"] = Base64(vertices.data(), vertices.size() * sizeof(float));
  (*data)["faces"] = Base64(faces.data(), faces.size() * sizeof(std::uint32_t));
}

nlohmann::json CameraJson(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double radius = std::max((hi - lo).norm() / 2, 1e-12);
  const double fov = 40.0;
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, -1.4, 0.9).normalized();
  const double distance = 1.15 * radius / std::sin(fov / 2 * M_PI / 180);
  const Eigen::Vector3d eye = centre + distance * direction;
  return {{"target", {centre.x(), centre.y(), centre.z()}},
          {"position", {eye.x(), eye.y(), eye.z()}},
          {"up", {0, 0, 1}},
          {"fov", fov},
          {"near", distance / 100},
          {"far", distance * 100}};
}

bool LooksLikeHdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::streamoff at = 0; in && at <= (std::streamoff{1} << 20); at = at ? 2 * at : 512) {
    char head[8] = {};
    in.seekg(at);
    if (!in.read(head, sizeof head)) return false;
    if (std::equal(head, head + 8, kSignature)) return true;
  }
  return false;
}

std::string ReadFileText(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read " + what + " (" + std::strerror(errno) + ")");
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

nlohmann::json ReadResultRecord(const std::string& path,
                                const std::optional<std::uint64_t>& episode) {
  const std::string text = ReadFileText(path, "the result");
  std::vector<nlohmann::json> records;
  try {
    records.push_back(nlohmann::json::parse(text));
  } catch (const nlohmann::json::parse_error&) {
    records.clear();
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      try {
        records.push_back(nlohmann::json::parse(line));
      } catch (const nlohmann::json::parse_error& e) {
        throw InputError(path + ": line " + std::to_string(number) +
                         " is not JSON (a result is one record or JSON Lines of them)");
      }
    }
  }
  if (records.empty()) throw InputError(path + ": holds no record");
  for (const auto& r : records) {
    if (!r.is_object() || !r.contains("contacts") || !r["contacts"].is_array() ||
        !r.value("settings", nlohmann::json::object()).is_object()) {
      throw InputError(path + ": not a trigrasp result (a record with \"contacts\")");
    }
  }
  if (!episode) {
    if (records.size() > 1) {
      throw InputError(path + ": holds " + std::to_string(records.size()) +
                       " records; --episode SEED picks one");
    }
    return records.front();
  }
  for (const auto& r : records) {
    if (r.contains("seed") && r["seed"].is_number() && r["seed"].get<std::uint64_t>() == *episode)
      return r;
  }
  throw InputError(path + ": holds no record of seed " + std::to_string(*episode));
}

void CheckSameMesh(const nlohmann::json& record, const MeshInput& input,
                   const std::string& result_path) {
  if (record.contains("mesh_hash")) {
    const std::string& hash = input.hash;
    if (record["mesh_hash"] != hash) {
      throw InputError(result_path + ": made on a mesh with hash " + record["mesh_hash"].dump() +
                       ", and " + input.path + " has hash \"" + hash + "\" (another mesh)");
    }
    return;
  }
  const TriangleMesh& mesh = input.mesh;
  if (record.contains("triangles") && record["triangles"] != nlohmann::json(mesh.num_faces())) {
    throw InputError(result_path + ": made on a mesh of " + record["triangles"].dump() +
                     " triangles, and " + input.path + " has " + std::to_string(mesh.num_faces()) +
                     " (another mesh)");
  }
  const double size = (mesh.bbox_max() - mesh.bbox_min()).norm();
  for (const auto& c : record["contacts"]) {
    if (!c.is_object() || !c.contains("face") || !c.contains("bary")) continue;
    const nlohmann::json& face = c["face"];
    const nlohmann::json& bary = c["bary"];
    if (!face.is_number_integer() || !bary.is_array() || bary.size() != 2 || !bary[0].is_number() ||
        !bary[1].is_number()) {
      throw InputError(result_path + ": a contact's face or bary is malformed");
    }
    SurfacePoint s;
    s.face = face.get<int>();
    s.alpha1 = bary[0].get<double>();
    s.alpha2 = bary[1].get<double>();
    const Eigen::Vector3d p = Vec(c.value("p", nlohmann::json()), result_path + ": a contact's p");
    if (s.face < 0 || s.face >= mesh.num_faces() || (s.Position(mesh) - p).norm() > 1e-9 * size) {
      throw InputError(result_path + ": its contacts do not lie on " + input.path +
                       " (another mesh)");
    }
  }
}

nlohmann::json PageData(const nlohmann::json& record, const MeshInput& input,
                        const std::string& result_path) {
  const TriangleMesh& mesh = input.mesh;
  const Eigen::Vector3d lo = mesh.bbox_min(), hi = mesh.bbox_max();
  const double radius = std::max((hi - lo).norm() / 2, 1e-12);
  nlohmann::json data;
  data["title"] = record.value("planner", std::string("result")) + " on " + input.path;
  AddMeshData(mesh, &data);
  data["contacts"] = nlohmann::json::array();
  for (const auto& c : record["contacts"]) {
    const Eigen::Vector3d p = Vec(c.value("p", nlohmann::json()), result_path + ": a contact's p");
    const Eigen::Vector3d n = Vec(c.value("n", nlohmann::json()), result_path + ": a contact's n");
    data["contacts"].push_back({{"p", {p.x(), p.y(), p.z()}}, {"n", {n.x(), n.y(), n.z()}}});
  }
  const nlohmann::json settings = record.value("settings", nlohmann::json::object());
  const nlohmann::json mu = settings.value("mu", nlohmann::json(0.5));
  if (!mu.is_number()) throw InputError(result_path + ": settings.mu is not a number");
  data["mu"] = mu;
  data["cone_length"] = 0.15 * radius;
  data["marker_radius"] = 0.025 * radius;
  data["paths"] = nlohmann::json::array();
  if (record.contains("paths") && record["paths"].is_array()) {
    for (const auto& path : record["paths"]) {
      if (!path.is_object() || !path.contains("positions") || !path["positions"].is_array()) {
        throw InputError(result_path + ": a path without \"positions\"");
      }
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : path["positions"]) {
        const Eigen::Vector3d x = Vec(p, result_path + ": a path's position");
        points.push_back({x.x(), x.y(), x.z()});
      }
      if (!points.empty()) data["paths"].push_back(points);
    }
  }
  if (record.contains("pose") && !record["pose"].is_null()) {
    const nlohmann::json& rows = record["pose"];
    Eigen::Matrix4d pose;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (!rows.is_array() || rows.size() != 4 || !rows[r].is_array() || rows[r].size() != 4 ||
            !rows[r][c].is_number()) {
          throw InputError(result_path + ": \"pose\" is not a 4x4 matrix");
        }
        pose(r, c) = rows[r][c].get<double>();
      }
    }
    const nlohmann::json jaw = settings.value("jaw", nlohmann::json::object());
    auto length = [&](const char* key) {
      if (!jaw.is_object() || !jaw.contains(key) || !jaw[key].is_number()) {
        throw InputError(result_path + ": a pose without settings.jaw." + key);
      }
      return jaw[key].get<double>();
    };
    JawBoxSizes sizes;
    sizes.max_width = length("max_width");
    sizes.finger_thickness = length("finger_thickness");
    sizes.finger_width = length("finger_width");
    sizes.finger_depth = length("finger_depth");
    // A record of a jaw without a palm's settings has none.
    if (jaw.contains("palm_width")) {
      sizes.palm_length = length("palm_length");
      sizes.palm_width = length("palm_width");
      sizes.palm_depth = length("palm_depth");
    }
    data["jaw"] = JawBoxesJson(pose, sizes);
  }
  nlohmann::json panel;
  for (const char* key : {"planner", "q", "force_closure", "evaluations", "seconds", "seed",
                          "width", "termination"}) {
    if (record.contains(key)) panel[key] = record[key];
  }
  panel["triangles"] = mesh.num_faces();
  panel["settings"] = settings;
  data["panel"] = panel;
  data["panel_width"] = kPanelWidth;
  data["camera"] = CameraJson(lo, hi);
  return data;
}

std::string ViewPage(const nlohmann::json& data, const std::string& bundle) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n<title>trigrasp view</title>\n"
         "<style>html,body{margin:0;height:100%;overflow:hidden;background:#fff;"
         "font:12px sans-serif}body{display:flex}#panel{box-sizing:border-box;width:" +
         std::to_string(kPanelWidth) +
         "px;flex:none;height:100%;overflow:auto;padding:8px;border-right:1px solid #ccc;"
         "background:#f6f6f6}#panel td{padding:0 4px 0 0;vertical-align:top}"
         "#panel td:first-child{white-space:nowrap;color:#444}#panel td+td{word-break:break-all}"
         "#view{flex:1;height:100%;overflow:hidden}.keys{color:#555;margin-top:8px}</style>\n"
         "</head>\n<body data-status=\"loading\"><div id=\"panel\"></div><div id=\"view\">"
         "</div>\n"
         "<script type=\"application/json\" id=\"trigrasp-data\">" +
         ScriptSafe(data.dump()) + "</script>\n<script>" + ScriptSafe(bundle) +
         "</script>\n</body></html>\n";
}

std::string DefaultPagePath(const std::string& result_path) {
  const std::size_t dot = result_path.find_last_of('.');
  const std::size_t slash = result_path.find_last_of('/');
  return (dot != std::string::npos && (slash == std::string::npos || dot > slash)
              ? result_path.substr(0, dot)
              : result_path) +
         ".html";
}

void WriteViewPage(const std::string& path, const std::string& page) {
  {
    std::ifstream existing(ResolveOutputPath(path), std::ios::binary);
    std::string head(4096, '\0');
    existing.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(existing.gcount()));
    if (!head.empty() && head.find("id=\"trigrasp-data\"") == std::string::npos) {
      throw InputError(path +
                       ": is not a trigrasp view page; refusing to overwrite it (use another "
                       "--out)");
    }
  }
  WriteFileAtomically(path, page);
}

OptionTable ViewTable(ViewOptions* options) {
  using T = ViewOptions;
  OptionGroup<T> g;
  Option out;
  out.name = "out";
  out.flag = "--out";
  out.metavar = "FILE";
  out.help = "the page (default: RESULT with .html for its extension)";
  out.section = "Episodes and output";
  g.options.push_back({out, [](const OptionValue& v, T* o) { o->out = std::get<std::string>(v); }});
  Option episode;
  episode.name = "episode";
  episode.flag = "--episode";
  episode.type = OptionType::kSeed;
  episode.metavar = "SEED";
  episode.help = "the record of this seed, of a JSON Lines RESULT";
  episode.section = "Episodes and output";
  episode.none_default = true;
  g.options.push_back(
      {episode, [](const OptionValue& v, T* o) { o->episode = std::get<std::uint64_t>(v); }});
  Option top;
  top.name = "top";
  top.flag = "--top";
  top.type = OptionType::kCount;
  top.metavar = "K";
  top.help = "its K best positives, >= 0 (default " + std::to_string(kDefaultTopGrasps) + ")";
  top.section = "A labels file";
  top.none_default = true;
  g.options.push_back({top, [](const OptionValue& v, T* o) {
                         const long k = static_cast<long>(std::get<long long>(v));
                         if (k < 0) throw InputError("expected K >= 0, got " + std::to_string(k));
                         o->top = k;
                       }});
  Option negatives;
  negatives.name = "negatives";
  negatives.flag = "--negatives";
  negatives.type = OptionType::kSwitch;
  negatives.help = "its K best negatives too";
  negatives.section = "A labels file";
  g.options.push_back(
      {negatives, [](const OptionValue& v, T* o) { o->negatives = std::get<bool>(v); }});
  OptionTable table;
  table.Add(std::move(g), options);
  return table;
}

}  // namespace trigrasp::app

// trigrasp.Mesh and trigrasp.load.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <climits>
#include <string>
#include <vector>

#include "app/records.h"
#include "bindings.h"
#include "convert.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/polygon_soup.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp::python {
namespace {

// The soup of the arrays, exactly as a file with these vertices and faces would be read.
PolygonSoup SoupOf(const py::handle& vertices, const py::handle& faces) {
  const DoubleArray V = AsDoubleArray(vertices, "vertices");
  RequireShape(V.ndim() == 2 && V.shape(1) == 3, V, "vertices", "(N, 3)");
  const IndexArray F = AsIndexArray(faces, "faces");
  RequireShape(F.ndim() == 2 && F.shape(1) >= 3, F, "faces", "(M, 3), or (M, k) with k >= 3");
  const py::ssize_t nv = V.shape(0), nf = F.shape(0), k = F.shape(1);
  if (nv > INT_MAX || nf * k > INT_MAX) {
    throw InputError("faces: at most " + std::to_string(INT_MAX) + " vertices and corners");
  }
  PolygonSoup soup;
  soup.format = "arrays";
  soup.points.resize(nv);
  const double* v = V.data();
  for (py::ssize_t i = 0; i < nv; ++i) soup.points[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  soup.starts.reserve(nf + 1);
  soup.indices.resize(nf * k);
  const std::int64_t* f = F.data();
  for (py::ssize_t p = 0; p < nf; ++p) {
    for (py::ssize_t c = 0; c < k; ++c) {
      const std::int64_t index = f[p * k + c];
      // The repair's own message, for an index that an int cannot hold either.
      if (index < 0 || index >= nv) {
        throw InputError("face " + std::to_string(p) + " has vertex index " +
                         std::to_string(index) + " out of range (" + std::to_string(nv) +
                         " vertices)");
      }
      soup.indices[p * k + c] = static_cast<int>(index);
    }
    soup.starts.push_back(static_cast<int>((p + 1) * k));
  }
  return soup;
}

Mesh MeshOfArrays(const py::handle& vertices, const py::handle& faces,
                  const py::handle& patch_ids) {
  PolygonSoup soup = SoupOf(vertices, faces);
  std::vector<int> patches;
  if (!patch_ids.is_none()) {
    const IndexArray ids = AsIndexArray(patch_ids, "patch_ids");
    RequireShape(ids.ndim() == 1 && ids.shape(0) == soup.num_polygons(), ids, "patch_ids",
                 "(M,), one per face");
    for (py::ssize_t i = 0; i < ids.size(); ++i) {
      if (ids.data()[i] < 0 || ids.data()[i] > INT_MAX) {
        throw InputError("patch_ids: " + std::to_string(ids.data()[i]) + " is not a patch id");
      }
      patches.push_back(static_cast<int>(ids.data()[i]));
    }
  }
  py::gil_scoped_release release;
  auto input = std::make_shared<app::MeshInput>(app::MeshInput{
      "", "", TriangleMesh(RepairPolygonSoup(soup, patches)), std::nullopt, {}, {}, 1.0});
  return Mesh{std::move(input)};
}

Mesh Load(const std::string& path, const std::string& patches,
          const app::MeshInputOptions& options) {
  py::gil_scoped_release release;
  return Mesh{std::make_shared<app::MeshInput>(app::LoadMeshInput(path, patches, options))};
}

// Mesh(...) and load(...): their parameters are arrays and paths, none an option of a command.
const app::OptionTable kNoOptions;

const Signature& MeshSignature() {
  static const Signature signature(
      "Mesh",
      {{"vertices", "array", "(N, 3) array of numbers", ""},
       {"faces", "array", "(M, 3) or (M, k) integer array", ""},
       {"patch_ids", "array | None", "(M,) patch ids, one per face", "", "None"}},
      kNoOptions, "None");
  return signature;
}

// load(...)'s options: the mesh's of the commands (units, strict, fill_holes).
const Signature& LoadSignature() {
  static const Signature signature = [] {
    app::MeshInputOptions options;
    return Signature(
        "load",
        {{"path", "str", "the mesh file", ""},
         {"patches", "str", "a patch file ('': the one beside the mesh, if any)", "", "''"}},
        app::MeshInputTable(&options), "Mesh");
  }();
  return signature;
}

// A str, or an os.PathLike as os.fspath gives it; TypeError otherwise.
std::string PathArgument(const Call& call, const std::string& name, const std::string& function) {
  const auto it = call.parameters.find(name);
  if (it == call.parameters.end()) return "";
  py::object value = it->second;
  if (!py::isinstance<py::str>(value) && py::hasattr(value, "__fspath__")) {
    value = py::module_::import("os").attr("fspath")(value);
  }
  if (!py::isinstance<py::str>(value)) {
    throw py::type_error(function + "(): " + name + " must be a str, got " +
                         py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
  }
  return value.cast<std::string>();
}

// A read-only view of a column-major #rows by 3 Eigen matrix, kept alive by `owner`.
template <typename Matrix>
py::array View(const Matrix& M, const py::handle& owner) {
  using Scalar = typename Matrix::Scalar;
  const auto s = static_cast<py::ssize_t>(sizeof(Scalar));
  py::array_t<Scalar> a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())},
                        {s, s * static_cast<py::ssize_t>(M.rows())}, M.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return std::move(a);
}

py::object PointOrNone(const Eigen::Vector3d& p) { return NewArray({p.x(), p.y(), p.z()}, {3}); }

}  // namespace

void BindMesh(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", R"(A triangle mesh, repaired and checked as the loader does it.

Mesh(vertices, faces, patch_ids=None)
    vertices   (N, 3) array of numbers (float64; float32 and integers are converted exactly)
    faces      (M, 3) integer array of vertex indices, or (M, k) polygons with k >= 3
               (triangulated); any integer dtype, any memory layout
    patch_ids  None, or (M,) integer patch ids, one per face; they follow their faces
               through triangulation and repair

The arrays go through the same repair as a mesh file (`trigrasp info --help`): identical
vertices merged, degenerate and repeated faces dropped, polygons triangulated, non-manifold
vertices split, faces oriented consistently and outward. Raises ValueError with the loader's
message for what cannot be planned on (no faces, an index out of range, a non-finite
coordinate, a non-manifold edge). Arrays of the repaired mesh are read-only views.)")
      .def(py::init([](const py::args& args, const py::kwargs& kwargs) {
             const Call call = MeshSignature().Bind(args, kwargs);
             const auto ids = call.parameters.find("patch_ids");
             return MeshOfArrays(call.parameters.at("vertices"), call.parameters.at("faces"),
                                 ids == call.parameters.end() ? py::none() : ids->second);
           }),
           MeshSignature().Text().c_str())
      .def_property_readonly(
          "vertices",
          [](py::object self) { return View(self.cast<const Mesh&>().mesh().vertices(), self); },
          "(N, 3) float64: the repaired mesh's vertices (read-only)")
      .def_property_readonly(
          "faces",
          [](py::object self) { return View(self.cast<const Mesh&>().mesh().faces(), self); },
          "(M, 3) int32: its triangles, counter-clockwise seen from outside (read-only)")
      .def_property_readonly(
          "face_normals",
          [](py::object self) {
            return View(self.cast<const Mesh&>().mesh().face_normals(), self);
          },
          "(M, 3) float64: outward unit normal of every face (read-only)")
      .def_property_readonly(
          "patch_ids",
          [](const Mesh& self) -> py::object {
            const std::vector<int>& ids = self.mesh().patch_ids();
            if (ids.empty()) return py::none();
            return NewIndexArray(std::vector<std::int64_t>(ids.begin(), ids.end()),
                                 {static_cast<py::ssize_t>(ids.size())});
          },
          "None, or (M,) int64: the patch of every face")
      .def_property_readonly(
          "path",
          [](const Mesh& self) -> py::object {
            if (self.input->path.empty()) return py::none();
            return py::str(self.input->path);
          },
          "the file it was loaded from, or None for a mesh built from arrays")
      .def_property_readonly(
          "load_options",
          [](const Mesh& self) {
            py::dict d;
            d["units"] = self.input->options.units;
            d["strict"] = self.input->options.strict;
            d["fill_holes"] = self.input->options.fill_holes;
            return d;
          },
          "dict: the units, strict and fill_holes it was loaded with (a Mesh built from arrays: "
          "the defaults); smooth() and plan_cloud() read its file with them")
      .def_property_readonly(
          "num_vertices", [](const Mesh& self) { return self.mesh().num_vertices(); },
          "number of vertices after repair")
      .def_property_readonly(
          "num_faces", [](const Mesh& self) { return self.mesh().num_faces(); },
          "number of triangles after repair")
      .def_property_readonly(
          "center_of_mass",
          [](const Mesh& self) { return PointOrNone(self.mesh().center_of_mass()); },
          "(3,) float64: volume centroid when closed, area centroid otherwise")
      .def_property_readonly(
          "max_radius", [](const Mesh& self) { return self.mesh().max_radius(); },
          "largest vertex distance from center_of_mass")
      .def(
          "info", [](const Mesh& self) { return ToPython(app::MeshInfoJson(*self.input)); },
          R"(info() -> dict

The fields `trigrasp info` prints, with the same names and values: vertices, triangles, closed,
boundary_edges, components, non_manifold_edges, non_manifold_vertices, degenerate_faces,
orientation_ambiguous, area, volume (None when open), center_of_mass, max_radius, bbox, and
when present out_of_range and patches.)")
      .def("__repr__", [](const Mesh& self) {
        const std::string where = self.input->path.empty() ? "arrays" : self.input->path;
        return "<trigrasp.Mesh " + where + ": " + std::to_string(self.mesh().num_vertices()) +
               " vertices, " + std::to_string(self.mesh().num_faces()) + " triangles>";
      });

  m.def(
      "load",
      [](const py::args& args, const py::kwargs& kwargs) {
        const Call call = LoadSignature().Bind(args, kwargs);
        app::MeshInputOptions options;
        app::OptionTable table = app::MeshInputTable(&options);
        Signature::Apply(call, &table);
        return Load(PathArgument(call, "path", "load"), PathArgument(call, "patches", "load"),
                    options);
      },
      (LoadSignature().Text() + R"(

Reads a mesh file as the command line does: OFF, OBJ, STL or PLY (by extension, any case),
scaled to metres from `units`, repaired as Mesh(...) says unless strict=True, with the patch file
PATH.patches.json beside it when there is one (or `patches`, a patch file's path). Raises ValueError "PATH: reason", the CLI's message, for a
missing, unreadable or invalid file.)")
          .c_str());
}

const Mesh& MeshArgument(const Call& call, const std::string& name, const std::string& function) {
  const py::object& value = call.parameters.at(name);
  if (!py::isinstance<Mesh>(value)) {
    throw py::type_error(function + "(): " + name + " must be a trigrasp.Mesh, got " +
                         py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
  }
  return value.cast<const Mesh&>();
}

}  // namespace trigrasp::python

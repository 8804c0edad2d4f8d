// The loader: read (read_soup.h), repair (repair_soup.h), then the TriangleMesh; and the writer.
#include "trigrasp/mesh/load_mesh.h"

#include <cmath>
#include <new>
#include <ostream>
#include <string>
#include <vector>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/mesh/internal/line_checks.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
using internal::Extension;
using internal::Lower;

TriangleMesh LoadMesh(const std::string& path, const std::vector<int>& patch_ids,
                      const LoadOptions& options) {
  {
    std::string why;
    if (!options.IsValid(&why)) throw InputError(why);
  }
  PolygonSoup soup = ReadPolygonSoup(path, options);  // its errors name the path already
  if (options.scale != 1.0) {
    for (auto& p : soup.points) {
      for (double& x : p) {
        x *= options.scale;
        // Finite as read; a scale can take a coordinate past double's range.
        if (!std::isfinite(x)) {
          throw InputError(path + ": a coordinate times the scale " + FormatFull(options.scale) +
                           " is beyond double's range");
        }
      }
    }
  }
  try {
    return TriangleMesh(RepairPolygonSoup(soup, patch_ids, options));
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": cannot build the mesh (more memory than there is)");
  }
}

void WriteMesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string ext = Lower(Extension(path));
  if (ext != ".off" && ext != ".obj")
    throw InputError(path + ": cannot write mesh format '" + Extension(path) +
                     "' (expected .off or .obj)");
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  // 17 significant digits, so that the file reads back to the same vertices.
  auto vertex = [&](std::ostream& out, int v) {
    out << FormatFull(V(v, 0)) << ' ' << FormatFull(V(v, 1)) << ' ' << FormatFull(V(v, 2)) << '\n';
  };
  WriteFileAtomically(path, [&](std::ostream& out) {
    if (ext == ".off") {
      out << "OFF\n" << mesh.num_vertices() << ' ' << mesh.num_faces() << " 0\n";
      for (int v = 0; v < V.rows(); ++v) vertex(out, v);
      for (int f = 0; f < F.rows(); ++f)
        out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
    } else {
      for (int v = 0; v < V.rows(); ++v) vertex(out << "v ", v);
      for (int f = 0; f < F.rows(); ++f)
        out << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << '\n';
    }
  });
}

}  // namespace trigrasp

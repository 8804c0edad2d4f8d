#pragma once

// A polygon soup: what a mesh file holds before anything is repaired.

#include <array>
#include <string>
#include <vector>

namespace trigrasp {

// Points and polygons of point indices, as a file lists them: nothing merged, dropped, split or
// reoriented (a polygon may have fewer than 3 corners; the repair skips it). Polygon p has the
// corners indices[starts[p]] .. indices[starts[p + 1] - 1].
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<int> starts{0};  // #polygons + 1 offsets into indices
  std::vector<int> indices;
  std::string format;  // "OFF", "OBJ", "STL" or "PLY"
  // What the reader skipped: the line (l) and point (p) elements of an OBJ file.
  int line_elements_ignored = 0;
  int point_elements_ignored = 0;

  int num_polygons() const { return static_cast<int>(starts.size()) - 1; }
  int polygon_size(int p) const { return starts[p + 1] - starts[p]; }
  const int* polygon(int p) const { return indices.data() + starts[p]; }
  void AddPolygon(const int* corners, int n) {
    indices.insert(indices.end(), corners, corners + n);
    starts.push_back(static_cast<int>(indices.size()));
  }
};

}  // namespace trigrasp

#pragma once

#include <string>
#include <vector>

namespace trigrasp::datasets {

// The generated text of one paper object: NAME.off and NAME.patches.json.
struct DatasetFiles {
  std::string name;          // joystick, c_shape, teapot, cube or sphere
  std::string off;           // the triangle mesh, OFF, faces counter-clockwise seen from outside
  std::string patches_json;  // its analytic surface patches and one patch id per face
};

// The five objects in Table I order: joystick, c_shape, teapot, cube, sphere.
std::vector<std::string> DatasetNames();

// The teapot's control points as shipped in the source tree (datasets/newell_teapot.json).
std::string DefaultTeapotPath();

// Builds the five objects (the joystick and the C shape with CGAL's corefinement). The text is
// the same, byte for byte, on every run. `teapot_json` is the path of the Newell teapot data.
// Throws InputError for an unreadable or malformed teapot file, and when a construction does not
// give the mesh it must (a count, a patch assignment or an orientation check fails).
std::vector<DatasetFiles> BuildDatasets(const std::string& teapot_json = DefaultTeapotPath());

// Writes NAME.off and NAME.patches.json of `files` into `out_dir` (created when missing), each
// file atomically (a temporary name, then a rename). Throws InputError when it cannot.
void WriteDatasets(const std::vector<DatasetFiles>& files, const std::string& out_dir);

}  // namespace trigrasp::datasets

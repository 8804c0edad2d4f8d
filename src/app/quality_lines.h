#pragma once

// One line of a `trigrasp quality` batch: parsed, checked and evaluated (the command's loop and
// the fuzzing harness both call it).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"
#include "app/robust.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::app {

// The batch's settings: the mesh of face/bary contacts (and of c and rho for every contacts line),
// the grasp model (a line may set its own mu, cone_edges, torque_origin and torque_scale), the
// evaluator and whether contacts lines get min_mu.
struct QualitySettings {
  std::string mesh_path;  // --mesh; "" for none
  // The unit of the mesh's and the lines' lengths (p, torque_origin, torque_scale), all scaled to
  // metres as they are read; wrenches lines are taken as they are.
  MeshInputOptions input;
  const TriangleMesh* mesh = nullptr;  // that mesh, once loaded (in metres)
  GraspModelOptions model;             // mu, cone_edges, metric, contact, torsion of it
  Evaluator evaluator = Evaluator::kFast;
  bool min_mu = false;
  RobustOptions robust;    // with samples: contacts lines get "robust" (the mesh is needed)
  std::uint64_t seed = 1;  // of the robust draws: line N takes stream kRobustStream + N
};

// `trigrasp quality`'s options, bound to *settings: the grasps (--mesh), the grasp model but for
// the torque convention (each line's, or the mesh's), and the evaluation.
OptionTable QualityTable(QualitySettings* settings);

// The output object of line `number` (1-based) with text `text`: {"q", "force_closure", ...}, or
// {"error": "line N: ..."} for a line that is not valid JSON or not a valid grasp. Never throws
// for any text.
nlohmann::json QualityOfLine(const std::string& text, long number, const QualitySettings& settings);

}  // namespace trigrasp::app

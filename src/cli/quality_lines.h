#pragma once

// One line of a `trigrasp quality` batch: parsed, checked and evaluated (the command's loop and
// the fuzzing harness both call it).

#include <string>

#include <nlohmann/json.hpp>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::cli {

// The batch's settings: --mesh (for face/bary contacts, and c and rho), --metric, --evaluator,
// --mu, --cone-edges.
struct QualitySettings {
  const TriangleMesh* mesh = nullptr;
  QualityOptions options;
  double mu = 0.5;
  int cone_edges = 8;
  ContactType contact = ContactType::kHard;  // --contact
  std::string torsion;                       // --torsion ("" for the default)
  bool min_mu = false;                       // --min-mu: contacts lines also get "min_mu"
};

// The output object of line `number` (1-based) with text `text`: {"q", "force_closure", ...}, or
// {"error": "line N: ..."} for a line that is not valid JSON or not a valid grasp. Never throws
// for any text.
nlohmann::json QualityOfLine(const std::string& text, long number, const QualitySettings& settings);

}  // namespace trigrasp::cli

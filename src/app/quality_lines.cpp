// One line of a `trigrasp quality` batch, from its text to its output object.
#include "app/quality_lines.h"

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "app/planning_options.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp::app {
namespace {

using nlohmann::json;

Eigen::Vector3d Vector3(const json& value, const std::string& what) {
  if (!value.is_array() || value.size() != 3) throw InputError(what + ": expected 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!value[k].is_number()) throw InputError(what + ": expected 3 numbers");
    v[k] = value[k].get<double>();
  }
  return v;
}

double Number(const json& value, const std::string& what) {
  if (!value.is_number()) throw InputError(what + ": expected a number");
  return value.get<double>();
}

int Integer(const json& value, const std::string& what) {
  if (!value.is_number_integer()) throw InputError(what + ": expected an integer");
  const auto x = value.get<long long>();
  if (x < -(1LL << 30) || x > (1LL << 30)) throw InputError(what + ": out of range");
  return static_cast<int>(x);
}

Wrenches ParseWrenches(const json& value) {
  if (!value.is_array() || value.empty()) {
    throw InputError("\"wrenches\": expected a non-empty array of 6-vectors");
  }
  Wrenches W(6, static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    const json& w = value[i];
    const std::string what = "wrench " + std::to_string(i);
    if (!w.is_array() || w.size() != 6) throw InputError(what + ": expected 6 numbers");
    for (int k = 0; k < 6; ++k) {
      if (!w[k].is_number()) throw InputError(what + ": expected 6 numbers");
      W(k, static_cast<Eigen::Index>(i)) = w[k].get<double>();
    }
  }
  return W;
}

json Evaluate(const json& line, long number, const QualitySettings& settings) {
  if (!line.is_object()) throw InputError("expected a JSON object");
  const bool has_wrenches = line.contains("wrenches");
  const bool has_contacts = line.contains("contacts");
  if (has_wrenches == has_contacts) {
    throw InputError("expected exactly one of \"wrenches\" and \"contacts\"");
  }
  QualityOptions options;
  options.metric = settings.model.metric;
  options.evaluator = settings.evaluator;
  Wrenches W;
  std::optional<double> min_mu;  // --min-mu, for a contacts line
  json robust;                   // --robust, for a contacts line
  if (has_wrenches) {
    W = ParseWrenches(line["wrenches"]);
    options.group_size = line.contains("group_size") ? Integer(line["group_size"], "\"group_size\"")
                                                     : settings.model.cone_edges;
  } else {
    const double metres = MetresPerUnit(settings.input.units);  // per unit of the line's lengths
    GraspModel model;
    model.mu = settings.model.mu;
    model.cone_edges = settings.model.cone_edges;
    if (settings.mesh) {
      model.torque_origin = settings.mesh->center_of_mass();
      model.torque_scale = settings.mesh->max_radius();
    }
    if (line.contains("mu")) model.mu = Number(line["mu"], "\"mu\"");
    if (line.contains("cone_edges")) {
      model.cone_edges = Integer(line["cone_edges"], "\"cone_edges\"");
    }
    if (line.contains("torque_origin")) {
      model.torque_origin = metres * Vector3(line["torque_origin"], "\"torque_origin\"");
    }
    if (line.contains("torque_scale")) {
      model.torque_scale = metres * Number(line["torque_scale"], "\"torque_scale\"");
    }
    model.contact = settings.model.contact;
    if (model.contact == ContactType::kSoft) {
      model.torsion = settings.model.torsion.LengthFor(model.torque_scale);
    }
    std::string why;
    if (!model.IsValid(&why)) throw InputError(why);
    const json& list = line["contacts"];
    if (!list.is_array() || list.empty()) {
      throw InputError("\"contacts\": expected a non-empty array");
    }
    std::vector<Contact> contacts;
    for (size_t i = 0; i < list.size(); ++i) {
      const json& c = list[i];
      const std::string what = "contact " + std::to_string(i);
      if (!c.is_object()) throw InputError(what + ": expected an object");
      try {
        if (c.contains("face") || c.contains("bary")) {
          if (!settings.mesh) throw InputError("\"face\"/\"bary\" contacts need --mesh");
          if (!c.contains("face") || !c.contains("bary")) {
            throw InputError("expected both \"face\" and \"bary\"");
          }
          const json& bary = c["bary"];
          if (!bary.is_array() || bary.size() != 2 || !bary[0].is_number() ||
              !bary[1].is_number()) {
            throw InputError("\"bary\": expected 2 numbers");
          }
          SurfacePoint point;
          point.face = Integer(c["face"], "\"face\"");
          point.alpha1 = bary[0].get<double>();
          point.alpha2 = bary[1].get<double>();
          contacts.push_back(ContactAt(*settings.mesh, point));
        } else {
          if (!c.contains("p") || !c.contains("n")) throw InputError("expected \"p\" and \"n\"");
          Contact contact;
          contact.p = metres * Vector3(c["p"], "\"p\"");
          contact.n_out = Vector3(c["n"], "\"n\"");
          contacts.push_back(contact);
        }
      } catch (const InputError& e) {
        throw InputError(what + ": " + e.what());
      }
    }
    W = ContactWrenches(contacts, model);
    options = GraspQualityOptions(model, settings.model.metric, settings.evaluator);
    if (settings.min_mu) {
      min_mu = MinimumFriction(contacts, model, settings.model.metric, settings.evaluator);
    }
    if (settings.robust.samples > 0) {
      if (!settings.mesh)
        throw InputError("--robust needs --mesh: the surface the contacts move on");
      const std::vector<RobustDraw> draws =
          DrawPerturbations(settings.robust, static_cast<int>(contacts.size()), model.mu,
                            settings.seed, kRobustStream + static_cast<std::uint64_t>(number));
      robust =
          RobustJson(settings.robust.samples,
                     RobustQuality(*settings.mesh, nullptr, contacts, model, settings.model.metric,
                                   settings.evaluator, draws, settings.nearest));
    }
  }
  const QualityResult r = EvaluateQuality(W, options);
  json out;
  out["q"] = r.q;
  out["force_closure"] = r.force_closure;
  out["evaluator"] = EvaluatorName(r.evaluator);
  out["metric"] = MetricName(options.metric);
  out["facets"] = r.facets;
  if (!r.degeneracy.empty()) out["degeneracy"] = r.degeneracy;
  if (r.has_facet) {
    out["facet"] = {
        {"normal", std::vector<double>(r.facet_normal.data(), r.facet_normal.data() + 6)},
        {"offset", r.facet_offset}};
  }
  if (min_mu) out["min_mu"] = std::isfinite(*min_mu) ? json(*min_mu) : json(nullptr);
  if (!robust.is_null()) out["robust"] = robust;
  return out;
}

}  // namespace

json QualityOfLine(const std::string& text, long number, const QualitySettings& settings) {
  try {
    return Evaluate(json::parse(text), number, settings);
  } catch (const json::parse_error& e) {
    return {{"error", "line " + std::to_string(number) + ": invalid JSON: " + e.what()}};
  } catch (const std::exception& e) {
    return {{"error", "line " + std::to_string(number) + ": " + e.what()}};
  }
}

OptionTable QualityTable(QualitySettings* settings) {
  using T = QualitySettings;
  OptionTable table;
  OptionGroup<T> grasps;
  Option mesh;
  mesh.name = "mesh";
  mesh.flag = "--mesh";
  mesh.metavar = "MESH";
  mesh.help =
      "OFF/OBJ/STL/PLY mesh of face/bary contacts, and of c and rho for every contacts line";
  mesh.section = "The grasps";
  grasps.options.push_back(
      {mesh, [](const OptionValue& v, T* s) { s->mesh_path = std::get<std::string>(v); }});
  table.Add(std::move(grasps), settings);
  OptionGroup<MeshInputOptions> input = MeshInputGroup();
  input["units"].option.help =
      "the unit of the mesh's coordinates and of each contacts line's p, torque_origin and "
      "torque_scale, m, cm, mm or in (default m): they are scaled to metres as they are read "
      "(wrenches lines are taken as they are)";
  for (OptionSpec<MeshInputOptions>& spec : input.options) spec.option.face = Face::kCommandLine;
  table.Add(std::move(input), &settings->input);
  // The torque convention is each line's (or the mesh's).
  OptionGroup<GraspModelOptions> model =
      GraspModelGroup().Without({"torque_scale", "torque_origin"});
  model["contact"].option.help =
      "contacts lines: point contacts with friction (hard, default) or soft fingers, which also "
      "resist a torsion about the normal of up to gamma times the normal force";
  model["torsion"].option.help =
      "soft contacts: gamma, a length or a multiple of rho such as 0.02rho, > 0 and at most 1e6 "
      "rho (default 0.05rho; rho the line's or the mesh's torque scale)";
  table.Add(std::move(model), &settings->model);
  OptionGroup<T> evaluation;
  Option evaluator = EvaluatorOption();
  evaluator.section = "The evaluation";
  evaluation.options.push_back({evaluator, [](const OptionValue& v, T* s) {
                                  s->evaluator = ParseEvaluator(std::get<std::string>(v));
                                }});
  Option min_mu;
  min_mu.name = "min_mu";
  min_mu.flag = "--min-mu";
  min_mu.type = OptionType::kSwitch;
  min_mu.help =
      "contacts lines also get \"min_mu\": the smallest mu in force closure, by bisection to "
      "1e-4 (null when no mu up to 10 is)";
  min_mu.section = "The evaluation";
  evaluation.options.push_back(
      {min_mu, [](const OptionValue& v, T* s) { s->min_mu = std::get<bool>(v); }});
  const Option seed = RobustSeedOption(
      "with --robust: seed of the draws; line N draws from its stream N (default 1)");
  evaluation.options.push_back(
      {seed, [](const OptionValue& v, T* s) { s->seed = std::get<std::uint64_t>(v); }});
  table.Add(std::move(evaluation), settings);
  table.Add(RobustGroup(), &settings->robust);
  return table;
}

}  // namespace trigrasp::app

// `trigrasp simulate`'s run: the grasps of a result file, each simulated (simulate_physics.h).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <Eigen/LU>

#include "app/mesh_input.h"
#include "app/simulate.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/grasp_quality.h"

namespace trigrasp::app {
namespace {

// The records of a result file: one JSON object, or JSON Lines of them.
std::vector<nlohmann::json> ReadRecords(const std::string& path, bool* single) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const nlohmann::json whole = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!whole.is_discarded()) {
    if (!whole.is_object()) throw InputError(path + ": not a trigrasp result (not a JSON object)");
    *single = true;
    return {whole};
  }
  *single = false;
  std::vector<nlohmann::json> records;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      throw InputError(path + ": line " + std::to_string(number) +
                       " is not a JSON object (expected a result or JSON Lines of results)");
    }
    records.push_back(j);
  }
  if (records.empty()) throw InputError(path + ": no records");
  return records;
}

Eigen::Vector3d ReadVec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + " is not [x, y, z]");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw InputError(where + " is not [x, y, z]");
    v(k) = j[k].get<double>();
  }
  if (!v.allFinite()) throw InputError(where + " is not finite");
  return v;
}

// The contacts of a record: each contact's "p" and "n" (a cloud contact's "true" mesh point
// when it has one).
std::vector<Contact> RecordContacts(const nlohmann::json& record, const std::string& where) {
  std::vector<Contact> contacts;
  if (!record.contains("contacts")) return contacts;
  if (!record["contacts"].is_array()) throw InputError(where + ": \"contacts\" is not an array");
  for (size_t i = 0; i < record["contacts"].size(); ++i) {
    const nlohmann::json* c = &record["contacts"][i];
    if (c->is_object() && c->contains("true") && (*c)["true"].is_object()) c = &(*c)["true"];
    const std::string at = where + ": contact " + std::to_string(i);
    if (!c->is_object() || !c->contains("p") || !c->contains("n")) {
      throw InputError(at + " has no \"p\" and \"n\"");
    }
    Contact contact{ReadVec3((*c)["p"], at + " \"p\""), ReadVec3((*c)["n"], at + " \"n\"")};
    if (std::abs(contact.n_out.norm() - 1.0) > 1e-6)
      throw InputError(at + " \"n\" is not a unit vector");
    contacts.push_back(contact);
  }
  return contacts;
}

// The grasp model a record was planned under (its "settings"; plan's defaults for what it does
// not say).
GraspModelOptions RecordModel(const nlohmann::json& record, const std::string& where) {
  GraspModelOptions o;
  if (!record.contains("settings") || !record["settings"].is_object()) return o;
  const nlohmann::json& s = record["settings"];
  try {
    if (s.contains("mu")) o.mu = s["mu"].get<double>();
    if (s.contains("cone_edges")) o.cone_edges = s["cone_edges"].get<int>();
    if (s.contains("metric")) o.metric = ParseMetric(s["metric"].get<std::string>());
    if (s.contains("torque_scale"))
      o.torque_scale = ParseTorqueScale(s["torque_scale"].get<std::string>());
    if (s.contains("torque_origin"))
      o.torque_origin = ParseTorqueOrigin(s["torque_origin"].get<std::string>());
    if (s.contains("contact")) o.contact = ParseContactType(s["contact"].get<std::string>());
    if (s.contains("torsion")) o.torsion = ParseTorsion(s["torsion"].get<std::string>());
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": \"settings\" has a field of the wrong type");
  } catch (const InputError& e) {
    throw InputError(where + ": settings: " + e.what());
  }
  std::string error;
  if (!o.IsValid(&error)) throw InputError(where + ": settings: " + error);
  return o;
}

// The jaw of a plan-jaw record: its "pose" and settings' "jaw" (the fingers' and palm's
// dimensions), or none when the record has no pose or no jaw settings.
std::optional<JawToSimulate> RecordJaw(const nlohmann::json& record, const std::string& where) {
  if (!record.contains("pose") || record["pose"].is_null() || !record.contains("settings") ||
      !record["settings"].is_object() || !record["settings"].contains("jaw")) {
    return std::nullopt;
  }
  JawToSimulate jaw;
  const nlohmann::json& pose = record["pose"];
  if (!pose.is_array() || pose.size() != 4)
    throw InputError(where + ": \"pose\" is not a 4x4 matrix");
  for (int r = 0; r < 4; ++r) {
    if (!pose[r].is_array() || pose[r].size() != 4) {
      throw InputError(where + ": \"pose\" is not a 4x4 matrix");
    }
    for (int c = 0; c < 4; ++c) {
      if (!pose[r][c].is_number()) throw InputError(where + ": \"pose\" is not a 4x4 matrix");
      jaw.pose(r, c) = pose[r][c].get<double>();
    }
  }
  const Eigen::Matrix3d R = jaw.pose.topLeftCorner<3, 3>();
  if (!jaw.pose.allFinite() || !(R.transpose() * R).isIdentity(1e-6) || !(R.determinant() > 0.0) ||
      !jaw.pose.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) {
    throw InputError(where + ": \"pose\" is not a rigid transform (a rotation and a translation)");
  }
  const nlohmann::json& s = record["settings"]["jaw"];
  if (!s.is_object()) throw InputError(where + ": settings: \"jaw\" is not an object");
  JawOptions& o = jaw.jaw;
  try {
    for (const auto& [name, field] : {std::pair<const char*, double*>{"max_width", &o.max_width},
                                      {"min_width", &o.min_width},
                                      {"finger_depth", &o.finger_depth},
                                      {"finger_width", &o.finger_width},
                                      {"finger_thickness", &o.finger_thickness},
                                      {"palm_length", &o.palm_length},
                                      {"palm_width", &o.palm_width},
                                      {"palm_depth", &o.palm_depth}}) {
      if (s.contains(name)) *field = s[name].get<double>();
    }
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": settings: \"jaw\" has a field of the wrong type");
  }
  std::string error;
  if (!o.IsValid(&error)) throw InputError(where + ": settings: jaw: " + error);
  return jaw;
}

nlohmann::json Vec6Json(const Eigen::Matrix<double, 6, 1>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) j.push_back(v(k));
  return j;
}

nlohmann::json NumberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

}  // namespace

SimulateOutput RunSimulate(const std::string& mesh_path, const std::string& result_path,
                           const SimulateSetup& setup) {
  std::string error;
  if (!PhysicsOptionsValid(setup.physics, &error)) throw InputError(error);
  SimulateOutput output;
  const std::vector<nlohmann::json> records = ReadRecords(result_path, &output.single);
  output.records = SimulateRecords(mesh_path, records, result_path, output.single, setup);
  return output;
}

std::vector<nlohmann::json> SimulateRecords(const std::string& mesh_path,
                                            const std::vector<nlohmann::json>& records,
                                            const std::string& result_path, bool single,
                                            const SimulateSetup& setup) {
  std::string error;
  if (!PhysicsOptionsValid(setup.physics, &error)) throw InputError(error);
  // The mesh as the grasps' command read it (its unit and loader choices), the same for all.
  const MeshInputOptions mesh_options =
      records.empty() ? MeshInputOptions{} : RecordMeshOptions(records[0], result_path);
  for (size_t r = 1; r < records.size(); ++r) {
    const MeshInputOptions o = RecordMeshOptions(records[r], result_path);
    if (o.units != mesh_options.units || o.strict != mesh_options.strict ||
        o.fill_holes != mesh_options.fill_holes) {
      throw InputError(result_path + ": line " + std::to_string(r + 1) +
                       " read its mesh with other --units/--strict/--fill-holes than line 1");
    }
  }
  MeshInputOptions read = mesh_options;
  if (!setup.units.empty()) {
    // A record of trigrasp says the unit it was planned in (its mesh_input); one made elsewhere
    // takes --units.
    for (size_t r = 0; r < records.size(); ++r) {
      const nlohmann::json& record = records[r];
      if (record.contains("mesh_input") && record["mesh_input"].is_object() &&
          record["mesh_input"].contains("units") && record["mesh_input"]["units"].is_string() &&
          record["mesh_input"]["units"].get<std::string>() != setup.units) {
        throw InputError("--units " + setup.units + ": " + result_path +
                         (single ? "" : ": line " + std::to_string(r + 1)) +
                         " was planned on the mesh read in " +
                         record["mesh_input"]["units"].get<std::string>());
      }
    }
    read.units = setup.units;
  }
  return SimulateRecords(LoadMeshInput(mesh_path, "", read), records, result_path, single, setup);
}

std::vector<nlohmann::json> SimulateRecords(const MeshInput& input,
                                            const std::vector<nlohmann::json>& records,
                                            const std::string& result_path, bool single,
                                            const SimulateSetup& setup) {
  std::string error;
  if (!PhysicsOptionsValid(setup.physics, &error)) throw InputError(error);
  // The fingertips the grasps were planned for (the planner's --fingertip-radius), unless
  // --fingertip-radius says: one radius for all, as the scene is one.
  PhysicsOptions physics = setup.physics;
  if (!(physics.fingertip_radius > 0.0) && !records.empty()) {
    const auto planned = [](const nlohmann::json& record) {
      const nlohmann::json* s = record.contains("settings") ? &record["settings"] : nullptr;
      return s != nullptr && s->is_object() && s->contains("fingertip_radius") &&
                     (*s)["fingertip_radius"].is_number()
                 ? (*s)["fingertip_radius"].get<double>()
                 : 0.0;
    };
    physics.fingertip_radius = planned(records[0]);
    for (size_t r = 1; r < records.size(); ++r) {
      if (planned(records[r]) != physics.fingertip_radius) {
        throw InputError(result_path + ": line " + std::to_string(r + 1) +
                         " was planned for another --fingertip-radius than line 1; give "
                         "simulate --fingertip-radius");
      }
    }
  }
  const PhysicsScene scene(input.mesh, physics);

  // Each grasp's contacts, model and Q (the exact evaluator, for its nearest facet).
  struct Job {
    GraspToSimulate grasp;
    GraspModel model;
    GraspModelOptions options;
    double q = std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<Job> jobs(records.size());
  for (size_t r = 0; r < records.size(); ++r) {
    const std::string where = result_path + (single ? "" : ": line " + std::to_string(r + 1));
    Job& job = jobs[r];
    job.grasp.contacts = RecordContacts(records[r], where);
    // A jaw planned with a gripper mesh is not the boxes': auto holds it by fingertips.
    const nlohmann::json& rec = records[r];
    const bool mesh_gripper = rec.contains("settings") && rec["settings"].is_object() &&
                              rec["settings"].contains("jaw") &&
                              rec["settings"]["jaw"].is_object() &&
                              rec["settings"]["jaw"].contains("gripper_mesh");
    if (mesh_gripper && setup.gripper == GripperChoice::kJaw) {
      throw InputError(where +
                       ": --gripper jaw holds a grasp by the jaw's boxes, and this one was "
                       "planned with a gripper mesh (--gripper-mesh); use --gripper fingertips");
    }
    if (setup.gripper != GripperChoice::kFingertips && !job.grasp.contacts.empty() &&
        !mesh_gripper) {
      job.grasp.jaw = RecordJaw(records[r], where);
      if (!job.grasp.jaw && setup.gripper == GripperChoice::kJaw) {
        throw InputError(where +
                         ": --gripper jaw needs a record of plan-jaw (its \"pose\" and "
                         "settings' \"jaw\")");
      }
      if (job.grasp.jaw && job.grasp.contacts.size() != 2) {
        throw InputError(where + ": a jaw's record needs two contacts, got " +
                         std::to_string(job.grasp.contacts.size()));
      }
    }
    job.options = RecordModel(records[r], where);
    job.model = MakeGraspModel(input.mesh, job.options);
    job.grasp.mu = job.model.mu;
    job.grasp.torsion = job.model.contact == ContactType::kSoft ? job.model.torsion : 0.0;
    job.grasp.torque_scale = job.model.torque_scale;
    if (!job.grasp.contacts.empty()) {
      const QualityResult q =
          GraspQuality(job.grasp.contacts, job.model, job.options.metric, Evaluator::kQhull);
      job.q = q.q;
      if (q.has_facet) job.grasp.facet_normal = q.facet_normal;
    }
  }

  std::vector<nlohmann::json> out(records.size());
  nlohmann::json settings = PhysicsSettingsJson(physics);
  settings["gripper"] = GripperChoiceName(setup.gripper);
  auto simulate = [&](size_t r) {
    const Job& job = jobs[r];
    nlohmann::json j;
    j["simulator"] = PhysicsVersion();
    j["mesh"] = input.path;
    j["mesh_hash"] = input.hash;
    j["result"] = result_path;
    j["grasp"] = r;
    if (records[r].contains("planner")) j["planner"] = records[r]["planner"];
    if (records[r].contains("seed")) j["grasp_seed"] = records[r]["seed"];
    if (records[r].contains("q")) j["q_record"] = records[r]["q"];
    j["q"] = NumberOrNull(job.q);
    j["contact"] = ContactTypeName(job.model.contact);
    j["settings"] = settings;
    // A record of plan-jaw without a grasp (no pair admitted) is still the jaw's.
    const bool jaw_record = records[r].contains("settings") && records[r]["settings"].is_object() &&
                            records[r]["settings"].contains("jaw") &&
                            !(records[r]["settings"]["jaw"].is_object() &&
                              records[r]["settings"]["jaw"].contains("gripper_mesh"));
    j["gripper"] = job.grasp.jaw || (job.grasp.contacts.empty() && jaw_record &&
                                     setup.gripper != GripperChoice::kFingertips)
                       ? "jaw"
                       : "fingertips";
    if (job.grasp.contacts.empty()) {
      j["held"] = false;
      j["failed"] = "no_contacts";
      j["message"] = "the record holds no grasp";
      out[r] = j;
      return;
    }
    const SimulationResult s = scene.Simulate(job.grasp);
    j["held"] = s.held;
    j["failed"] = s.held ? nlohmann::json() : nlohmann::json(SimulationOutcomeName(s.outcome));
    if (!s.message.empty()) j["message"] = s.message;
    j["contacts"] = nlohmann::json::array();
    for (const FingerContactError& f : s.fingers) {
      j["contacts"].push_back(
          {{"touching", f.touching},
           {"distance", f.touching ? nlohmann::json(f.distance) : nlohmann::json()},
           {"normal_angle", f.touching ? nlohmann::json(f.normal_angle) : nlohmann::json()}});
    }
    j["gravity_held"] = s.gravity_held;
    j["directions"] = nlohmann::json::array();
    for (const auto& u : s.directions) j["directions"].push_back(Vec6Json(u));
    j["loads"] = s.loads;
    j["q_sim"] = s.loads.empty() ? nlohmann::json() : nlohmann::json(s.q_sim);
    j["q_sim_facet"] = NumberOrNull(s.q_sim_facet);
    j["penetration"] = s.penetration;
    j["penetration_warning"] = s.penetration_warning;
    j["prisms"] = s.prisms;
    j["mass"] = s.mass;
    j["grip"] = s.grip;
    j["fingertip_radius"] = s.jaw ? nlohmann::json() : nlohmann::json(s.fingertip_radius);
    j["lift_held"] = s.jaw ? nlohmann::json(s.lift_held) : nlohmann::json();
    j["shake_held"] = s.jaw ? nlohmann::json(s.shake_held) : nlohmann::json();
    if (s.physics_warnings > 0) j["physics_warnings"] = s.physics_warnings;
    j["seconds"] = s.seconds;
    out[r] = j;
  };
  int threads = setup.threads > 0
                    ? setup.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(records.size()));
  std::atomic<size_t> next{0};
  std::vector<std::string> errors(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        for (size_t r; (r = next++) < records.size();) simulate(r);
      } catch (const std::exception& e) {
        errors[t] = e.what();
        next = records.size();
      }
    });
  }
  for (std::thread& t : pool) t.join();
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError(e);
  }
  return out;
}

}  // namespace trigrasp::app

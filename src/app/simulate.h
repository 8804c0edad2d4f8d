#pragma once

// `trigrasp simulate`: every grasp of a result checked in physics. The options (this header and
// simulate.cpp, in the core application layer, so that the command line and Python build their
// flags and keywords without MuJoCo) and the run (simulate_run.cpp, target trigrasp_app_simulate,
// which links MuJoCo).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"
#include "app/simulate_physics.h"

namespace trigrasp::app {

struct SimulateSetup {
  // The unit of the mesh file's coordinates; "" for the one its result was planned with (the
  // records' settings, m when they do not say).
  std::string units;
  PhysicsOptions physics;
  GripperChoice gripper = GripperChoice::kAuto;
  int threads = 0;  // grasps simulated at once; 0: all cores
  std::string out;  // the command line's file; "" for stdout
};

// False, and says why in *error ("timestep must be > 0, got 0").
bool PhysicsOptionsValid(const PhysicsOptions& options, std::string* error);

// `trigrasp simulate`'s options, bound to *setup.
OptionTable SimulateTable(SimulateSetup* setup);

// The settings part of a simulate record: every physics option.
nlohmann::json PhysicsSettingsJson(const PhysicsOptions& options);

// The grasps of a result file (a record of plan, plan-jaw, sample, smooth or plan-cloud, or JSON
// Lines of them), each simulated on the mesh: one record per grasp, in the file's order
// (docs/formats.md, "simulate"). `single` says whether the file held one record (then the command
// writes one JSON object, else JSON Lines). Throws InputError "PATH: why" for a bad file.
struct SimulateOutput {
  std::vector<nlohmann::json> records;
  bool single = false;
};
SimulateOutput RunSimulate(const std::string& mesh_path, const std::string& result_path,
                           const SimulateSetup& setup);

// The same for records in memory (Python's dicts); `where` names them in messages.
std::vector<nlohmann::json> SimulateRecords(const std::string& mesh_path,
                                            const std::vector<nlohmann::json>& records,
                                            const std::string& where, bool single,
                                            const SimulateSetup& setup);
// The same on a mesh already read (label --simulate: scaled as its manifest says).
std::vector<nlohmann::json> SimulateRecords(const MeshInput& input,
                                            const std::vector<nlohmann::json>& records,
                                            const std::string& where, bool single,
                                            const SimulateSetup& setup);

}  // namespace trigrasp::app

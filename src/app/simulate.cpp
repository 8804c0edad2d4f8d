#include "app/simulate.h"

#include <cmath>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::app {
namespace {

constexpr const char* kBodySection = "The object and the fingertips (metres, kilograms, newtons)";
constexpr const char* kTestSection = "The tests (seconds; thresholds)";
constexpr const char* kJawSection = "The jaw (plan-jaw's records; metres, seconds)";
constexpr const char* kRunSection = "Runs and output";

bool Fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

std::string Shortest(double x) { return FormatShortest(x); }

// A number option bound to a double field of PhysicsOptions.
OptionSpec<SimulateSetup> Number(const char* name, const char* flag, const char* metavar,
                                 const std::string& help, const char* section,
                                 double PhysicsOptions::*field) {
  return {
      MakeOption(name, flag, OptionType::kNumber, metavar, help, section),
      [field](const OptionValue& v, SimulateSetup* s) { s->physics.*field = std::get<double>(v); },
      [field](const SimulateSetup& s) { return OptionValue(s.physics.*field); }};
}

OptionSpec<SimulateSetup> Integer(const char* name, const char* flag, const char* metavar,
                                  const std::string& help, const char* section,
                                  int PhysicsOptions::*field) {
  return {MakeOption(name, flag, OptionType::kInteger, metavar, help, section),
          [field](const OptionValue& v, SimulateSetup* s) {
            s->physics.*field = static_cast<int>(std::get<long long>(v));
          },
          [field](const SimulateSetup& s) {
            return OptionValue(static_cast<long long>(s.physics.*field));
          }};
}

}  // namespace

const char* GripperChoiceName(GripperChoice choice) {
  switch (choice) {
    case GripperChoice::kAuto:
      return "auto";
    case GripperChoice::kFingertips:
      return "fingertips";
    case GripperChoice::kJaw:
      return "jaw";
  }
  return "";
}

GripperChoice ParseGripperChoice(const std::string& name) {
  for (GripperChoice c : {GripperChoice::kAuto, GripperChoice::kFingertips, GripperChoice::kJaw}) {
    if (name == GripperChoiceName(c)) return c;
  }
  throw InputError("unknown gripper '" + name + "' (expected auto, fingertips or jaw)");
}

bool PhysicsOptionsValid(const PhysicsOptions& o, std::string* error) {
  auto positive = [&](const char* name, double x) {
    if (std::isfinite(x) && x > 0.0) return true;
    return Fail(error, std::string(name) + " must be > 0, got " + Shortest(x));
  };
  auto non_negative = [&](const char* name, double x) {
    if (std::isfinite(x) && x >= 0.0) return true;
    return Fail(error, std::string(name) + " must be >= 0, got " + Shortest(x));
  };
  if (!positive("density", o.density) || !non_negative("mass", o.mass) ||
      !non_negative("grip", o.grip) || !positive("grip_weights", o.grip_weights) ||
      !non_negative("fingertip_radius", o.fingertip_radius) || !positive("preload", o.preload) ||
      !positive("timestep", o.timestep) || !non_negative("settle", o.settle_seconds) ||
      !non_negative("gravity_time", o.gravity_seconds) || !positive("ramp", o.ramp_seconds) ||
      !non_negative("hold", o.hold_seconds) || !positive("move_threshold", o.move_threshold) ||
      !positive("turn_threshold", o.turn_threshold) || !positive("min_load", o.min_load) ||
      !non_negative("min_q_sim", o.min_q_sim) ||
      !positive("penetration_warning", o.penetration_warning) || !non_negative("lift", o.lift) ||
      !positive("lift_time", o.lift_seconds) ||
      !non_negative("shake_amplitude", o.shake_amplitude) ||
      !positive("shake_frequency", o.shake_frequency) ||
      !positive("closing_speed", o.closing_speed)) {
    return false;
  }
  if (!(o.timestep <= 0.01)) {
    return Fail(error, "timestep must be at most 0.01 s, got " + Shortest(o.timestep));
  }
  if (!(std::isfinite(o.max_load) && o.max_load > o.min_load)) {
    return Fail(error, "max_load must be above min_load (" + Shortest(o.min_load) + "), got " +
                           Shortest(o.max_load));
  }
  if (o.directions < 0 || o.directions > 10000) {
    return Fail(error, "directions must be in [0, 10000], got " + std::to_string(o.directions));
  }
  if (o.bisections < 0 || o.bisections > 60) {
    return Fail(error, "bisections must be in [0, 60], got " + std::to_string(o.bisections));
  }
  if (o.shake_cycles < 0 || o.shake_cycles > 1000) {
    return Fail(error, "shake_cycles must be in [0, 1000], got " + std::to_string(o.shake_cycles));
  }
  if (!(o.wall_fraction > 0.0 && o.wall_fraction < 0.5)) {
    return Fail(error, "wall_fraction must be in (0, 0.5), got " + Shortest(o.wall_fraction));
  }
  return true;
}

OptionTable SimulateTable(SimulateSetup* setup) {
  using T = SimulateSetup;
  const PhysicsOptions d;
  OptionGroup<T> g;
  g.check_name = "physics";
  g.is_valid = [](const T& s, std::string* error) { return PhysicsOptionsValid(s.physics, error); };
  const char* body = kBodySection;
  const char* test = kTestSection;
  g.options.push_back(
      Number("density", "--density", "KG_M3",
             "the object's density in kg/m^3 (default 500), when --mass is not given", body,
             &PhysicsOptions::density));
  g.options.push_back(Number("mass", "--mass", "KG",
                             "the object's mass in kg (default: from --density and the volume)",
                             body, &PhysicsOptions::mass));
  g.options.push_back(Number("grip", "--grip", "N",
                             "each finger's pressing force in newtons, a fingertip's spring or a "
                             "jaw finger's closing force (default: --grip-weights times the "
                             "object's weight, shared by the fingers)",
                             body, &PhysicsOptions::grip));
  g.options.push_back(Number("grip_weights", "--grip-weights", "X",
                             "the total grip as a multiple of the weight, when --grip is not "
                             "given (default " +
                                 Shortest(d.grip_weights) + ")",
                             body, &PhysicsOptions::grip_weights));
  g.options.push_back(Number("fingertip_radius", "--fingertip-radius", "M",
                             "the fingertip spheres' radius in m (default: the record's "
                             "planned --fingertip-radius, else min(5 mm, 0.1 x the largest "
                             "radius))",
                             body, &PhysicsOptions::fingertip_radius));
  g.options.push_back(Number("preload", "--preload", "M",
                             "each finger's spring rests this far below the surface, in m "
                             "(default " +
                                 Shortest(d.preload) + ")",
                             body, &PhysicsOptions::preload));
  g.options.push_back(Number("timestep", "--timestep", "S",
                             "MuJoCo's timestep in s (default " + Shortest(d.timestep) + ")", test,
                             &PhysicsOptions::timestep));
  g.options.push_back(
      Number("settle", "--settle", "S",
             "the settle without gravity (default " + Shortest(d.settle_seconds) + " s)", test,
             &PhysicsOptions::settle_seconds));
  g.options.push_back(Number(
      "gravity_time", "--gravity-time", "S",
      "gravity along each of +-x, +-y, +-z (default " + Shortest(d.gravity_seconds) + " s each)",
      test, &PhysicsOptions::gravity_seconds));
  g.options.push_back(Number("ramp", "--ramp", "S",
                             "a wrench probe's ramp (default " + Shortest(d.ramp_seconds) + " s)",
                             test, &PhysicsOptions::ramp_seconds));
  g.options.push_back(
      Number("hold", "--hold", "S",
             "a wrench probe's hold after the ramp (default " + Shortest(d.hold_seconds) + " s)",
             test, &PhysicsOptions::hold_seconds));
  g.options.push_back(Number("move_threshold", "--move-threshold", "X",
                             "held while the centre of mass moved less than X times the largest "
                             "radius (default " +
                                 Shortest(d.move_threshold) + ")",
                             test, &PhysicsOptions::move_threshold));
  g.options.push_back(
      Number("turn_threshold", "--turn-threshold", "RAD",
             "and the object turned less than RAD (default " + Shortest(d.turn_threshold) + ")",
             test, &PhysicsOptions::turn_threshold));
  g.options.push_back(Integer("directions", "--directions", "N",
                              "random unit wrench directions (force, torque / largest radius), "
                              "besides Q's nearest facet's (default " +
                                  std::to_string(d.directions) + ")",
                              test, &PhysicsOptions::directions));
  g.options.push_back(Integer("bisections", "--bisections", "N",
                              "halvings of each direction's load bracket, in log scale (default " +
                                  std::to_string(d.bisections) + ")",
                              test, &PhysicsOptions::bisections));
  g.options.push_back(
      Number("min_load", "--min-load", "X",
             "the bracket's low end, times the total grip (default " + Shortest(d.min_load) + ")",
             test, &PhysicsOptions::min_load));
  g.options.push_back(
      Number("max_load", "--max-load", "X",
             "the bracket's high end, times the total grip (default " + Shortest(d.max_load) + ")",
             test, &PhysicsOptions::max_load));
  g.options.push_back(Number("min_q_sim", "--min-q-sim", "X",
                             "the wrench test passes when q_sim, the least load held over the "
                             "directions over the total grip, is at least X (default " +
                                 Shortest(d.min_q_sim) + ")",
                             test, &PhysicsOptions::min_q_sim));
  g.options.push_back(Number("penetration_warning", "--penetration-warning", "X",
                             "warn when a fingertip sinks deeper than X times its prism's depth "
                             "(default " +
                                 Shortest(d.penetration_warning) + ")",
                             test, &PhysicsOptions::penetration_warning));
  Option units = MakeOption("units", "--units", OptionType::kChoice, "U",
                            "the unit of MESH's coordinates, m, cm, mm or in (default: the one "
                            "the result was planned with, m when it does not say); a result "
                            "planned on the mesh read in another unit is refused",
                            body);
  units.choices = MeshUnits();
  g.options.push_back(
      {units, [](const OptionValue& v, T* s) { s->units = Choose(v, MeshUnits()); }});
  const char* jaw = kJawSection;
  Option gripper = MakeOption("gripper", "--gripper", OptionType::kChoice, "G",
                              "what holds each grasp: auto (default) the jaw for a record of "
                              "plan-jaw (planned with the boxes) and fingertips for the others; "
                              "fingertips; or jaw (every record must be such a plan-jaw's)",
                              jaw);
  gripper.choices = {"auto", "fingertips", "jaw"};
  g.options.push_back(
      {gripper,
       [](const OptionValue& v, T* s) {
         s->gripper = ParseGripperChoice(std::get<std::string>(v));
       },
       [](const T& s) { return OptionValue(std::string(GripperChoiceName(s.gripper))); }});
  g.options.push_back(Number("lift", "--lift", "M",
                             "after gravity the gripper lifts by M back along its approach, "
                             "gravity along the approach (default " +
                                 Shortest(d.lift) + " m)",
                             jaw, &PhysicsOptions::lift));
  g.options.push_back(
      Number("lift_time", "--lift-time", "S",
             "in S seconds, at rest at both ends (default " + Shortest(d.lift_seconds) + ")", jaw,
             &PhysicsOptions::lift_seconds));
  g.options.push_back(Number("shake_amplitude", "--shake-amplitude", "M",
                             "then it shakes up and down by M about M above the lifted height "
                             "(default " +
                                 Shortest(d.shake_amplitude) + " m)",
                             jaw, &PhysicsOptions::shake_amplitude));
  g.options.push_back(Number("shake_frequency", "--shake-frequency", "HZ",
                             "at HZ (default " + Shortest(d.shake_frequency) + ")", jaw,
                             &PhysicsOptions::shake_frequency));
  g.options.push_back(Integer("shake_cycles", "--shake-cycles", "N",
                              "for N cycles (default " + std::to_string(d.shake_cycles) + ")", jaw,
                              &PhysicsOptions::shake_cycles));
  g.options.push_back(Number("closing_speed", "--closing-speed", "M_S",
                             "the fingers close at most this fast before the settle (default " +
                                 Shortest(d.closing_speed) + " m/s)",
                             jaw, &PhysicsOptions::closing_speed));
  g.options.push_back(
      {MakeOption("seed", "--seed", OptionType::kSeed, "S",
                  "seed of the random wrench directions (default 1)", kRunSection),
       [](const OptionValue& v, T* s) { s->physics.seed = std::get<std::uint64_t>(v); },
       [](const T& s) { return OptionValue(s.physics.seed); }});
  g.options.push_back(
      {MakeOption("threads", "--threads", OptionType::kInteger, "T",
                  "grasps simulated at once, 0 for all cores (default); the "
                  "result does not depend on it",
                  kRunSection),
       [](const OptionValue& v, T* s) { s->threads = static_cast<int>(std::get<long long>(v)); },
       [](const T& s) { return OptionValue(static_cast<long long>(s.threads)); },
       [](const T& s, std::string* error) {
         if (s.threads >= 0) return true;
         return Fail(error, "threads must be >= 0, got " + std::to_string(s.threads));
       }});
  Option out = MakeOption("out", "--out", OptionType::kText, "FILE",
                          "write the records to FILE (default: stdout)", kRunSection);
  out.face = Face::kCommandLine;
  g.options.push_back({out, [](const OptionValue& v, T* s) { s->out = std::get<std::string>(v); }});
  OptionTable table;
  table.Add(std::move(g), setup);
  return table;
}

nlohmann::json PhysicsSettingsJson(const PhysicsOptions& o) {
  return {{"density", o.density},
          {"mass", o.mass},
          {"grip", o.grip},
          {"grip_weights", o.grip_weights},
          {"fingertip_radius", o.fingertip_radius},
          {"preload", o.preload},
          {"timestep", o.timestep},
          {"settle", o.settle_seconds},
          {"gravity_time", o.gravity_seconds},
          {"ramp", o.ramp_seconds},
          {"hold", o.hold_seconds},
          {"move_threshold", o.move_threshold},
          {"turn_threshold", o.turn_threshold},
          {"directions", o.directions},
          {"bisections", o.bisections},
          {"min_load", o.min_load},
          {"max_load", o.max_load},
          {"min_q_sim", o.min_q_sim},
          {"penetration_warning", o.penetration_warning},
          {"wall_fraction", o.wall_fraction},
          {"seed", o.seed},
          {"lift", o.lift},
          {"lift_time", o.lift_seconds},
          {"shake_amplitude", o.shake_amplitude},
          {"shake_frequency", o.shake_frequency},
          {"shake_cycles", o.shake_cycles},
          {"closing_speed", o.closing_speed}};
}

}  // namespace trigrasp::app

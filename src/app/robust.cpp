#include "app/robust.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "trigrasp/check.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/random.h"

namespace trigrasp::app {

bool RobustOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  why.precision(17);
  auto bad = [](double v) { return !(v >= 0.0) || !std::isfinite(v); };
  if (samples < 0 || samples > 100000)
    why << "samples must be in [0, 100000], got " << samples;
  else if (bad(contact_std))
    why << "contact_std must be finite and >= 0, got " << contact_std;
  else if (bad(mu_std))
    why << "mu_std must be finite and >= 0, got " << mu_std;
  else if (bad(translation_std))
    why << "translation_std must be finite and >= 0, got " << translation_std;
  else if (bad(rotation_std))
    why << "rotation_std must be finite and >= 0, got " << rotation_std;
  else
    return true;
  if (error) *error = why.str();
  return false;
}

OptionGroup<RobustOptions> RobustGroup() {
  using T = RobustOptions;
  OptionGroup<T> g;
  auto number = [](const char* name, const char* flag, const char* help, double T::*field) {
    return OptionSpec<T>{MakeOption(name, flag, OptionType::kNumber, "S", help, kRobustSection),
                         [field](const OptionValue& v, T* o) { o->*field = std::get<double>(v); },
                         [field](const T& o) { return OptionValue(o.*field); }};
  };
  g.options.push_back(
      {MakeOption("robust", "--robust", OptionType::kCount, "SAMPLES",
                  "robust scores from SAMPLES perturbed draws per grasp: the probability of force "
                  "closure (pfc) and the mean and 5th percentile of Q (default 0: none)",
                  kRobustSection),
       [](const OptionValue& v, T* o) { o->samples = std::get<long long>(v); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.samples)); }});
  g.options.push_back(number("contact_std", "--contact-std",
                             "standard deviation of a contact's move along the surface, mesh units "
                             "(metres; default 0.0025)",
                             &T::contact_std));
  g.options.push_back(number("mu_std", "--mu-std",
                             "standard deviation of the friction coefficient (default 0.1)",
                             &T::mu_std));
  g.options.push_back(number("translation_std", "--translation-std",
                             "standard deviation of the object's position, mesh units (metres; "
                             "default 0.005)",
                             &T::translation_std));
  g.options.push_back(number("rotation_std", "--rotation-std",
                             "standard deviation of the object's rotation, radians (default 0.05)",
                             &T::rotation_std));
  g.check_name = "robust";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  return g;
}

Option RobustSeedOption(const std::string& help) {
  Option seed;
  seed.name = "seed";
  seed.flag = "--seed";
  seed.type = OptionType::kSeed;
  seed.metavar = "S";
  seed.help = help;
  seed.section = kRobustSection;
  return seed;
}

std::vector<RobustDraw> DrawPerturbations(const RobustOptions& options, int contacts, double mu,
                                          std::uint64_t seed, std::uint64_t stream) {
  Rng rng = StreamRng(seed, stream);
  auto normal3 = [&rng]() {
    // Three draws in a fixed order (the order of evaluation of a constructor's arguments is not).
    const double x = StandardNormal(rng);
    const double y = StandardNormal(rng);
    const double z = StandardNormal(rng);
    return Eigen::Vector3d(x, y, z);
  };
  std::vector<RobustDraw> draws(options.samples);
  for (RobustDraw& d : draws) {
    const Eigen::Vector3d r = options.rotation_std * normal3();
    d.rotation = r.norm() > 0.0 ? Eigen::AngleAxisd(r.norm(), r / r.norm()).toRotationMatrix()
                                : Eigen::Matrix3d::Identity();
    d.translation = options.translation_std * normal3();
    d.offsets.resize(contacts);
    for (Eigen::Vector3d& e : d.offsets) e = options.contact_std * normal3();
    d.mu = std::max(0.0, mu + options.mu_std * StandardNormal(rng));
  }
  return draws;
}

std::vector<Contact> PerturbedContacts(const TriangleMesh& mesh, const JawScene* scene,
                                       const std::vector<Contact>& contacts, const RobustDraw& draw,
                                       const ClosestPoints* nearest) {
  const Eigen::Vector3d c = mesh.center_of_mass();
  auto moved = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(draw.rotation * (p - c) + c + draw.translation);
  };
  std::vector<Contact> out;
  if (scene != nullptr) {
    TRIGRASP_CHECK(contacts.size() == 2 && draw.offsets.size() >= 1, "a jaw has two contacts");
    const Eigen::Vector3d axis = (contacts[1].p - contacts[0].p).normalized();
    const Eigen::Vector3d& e = draw.offsets[0];
    const Eigen::Vector3d mid =
        moved((contacts[0].p + contacts[1].p) / 2) + (e - e.dot(axis) * axis);
    const auto pair = scene->ClosingContacts(mid, draw.rotation * axis);
    if (!pair) return out;
    out.push_back(ContactAt(mesh, pair->first));
    out.push_back(ContactAt(mesh, pair->second));
    return out;
  }
  TRIGRASP_CHECK(draw.offsets.size() == contacts.size(), "one offset per contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d& n = contacts[i].n_out;
    const Eigen::Vector3d& e = draw.offsets[i];
    const Eigen::Vector3d p = moved(contacts[i].p) + (e - e.dot(n) * n);
    out.push_back(ContactAt(mesh, nearest != nullptr ? (*nearest)(p) : ClosestPoint(mesh, p)));
  }
  return out;
}

RobustScores ScoresOf(std::vector<double> q) {
  TRIGRASP_CHECK(!q.empty(), "robust scores of no draws");
  RobustScores s;
  double sum = 0.0;
  long closed = 0;
  for (const double v : q) {
    sum += v;
    closed += v > 0.0 ? 1 : 0;
  }
  s.pfc = static_cast<double>(closed) / q.size();
  s.q_mean = sum / q.size();
  std::sort(q.begin(), q.end());
  const double position = 0.05 * (q.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(position));
  const std::size_t hi = std::min(lo + 1, q.size() - 1);
  s.q_p05 = q[lo] + (position - lo) * (q[hi] - q[lo]);
  return s;
}

nlohmann::json RobustJson(long samples, const RobustScores& scores) {
  return {{"samples", samples},
          {"pfc", scores.pfc},
          {"q_mean", scores.q_mean},
          {"q_p05", scores.q_p05}};
}

RobustScores RobustQuality(const TriangleMesh& mesh, const JawScene* scene,
                           const std::vector<Contact>& contacts, const GraspModel& model,
                           Metric metric, Evaluator evaluator, const std::vector<RobustDraw>& draws,
                           const ClosestPoints* nearest) {
  std::vector<double> q;
  q.reserve(draws.size());
  GraspModel perturbed = model;
  for (const RobustDraw& d : draws) {
    const std::vector<Contact> moved = PerturbedContacts(mesh, scene, contacts, d, nearest);
    if (moved.empty()) {
      q.push_back(0.0);
      continue;
    }
    perturbed.mu = d.mu;
    q.push_back(GraspQuality(moved, perturbed, metric, evaluator).q);
  }
  return ScoresOf(std::move(q));
}

}  // namespace trigrasp::app

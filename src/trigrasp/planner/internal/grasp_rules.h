#pragma once

// What a grasp must obey beyond lying on the surface: a hand's reach (PlannerOptions::max_span),
// a jaw's opening and its fingers' room (jaw_rules.h). Algorithm 1 draws its random grasps under
// the rules and takes no candidate that breaks them. Internal to the planner.

#include <cmath>
#include <string>
#include <vector>

#include "trigrasp/format_number.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/random_grasp.h"
#include "trigrasp/random.h"

namespace trigrasp::internal {

template <typename Location>
class GraspRules {
 public:
  virtual ~GraspRules() = default;

  // True for no rule at all: draws are RandomGrasp, every candidate is admitted, and the planner
  // asks nothing (the paper's planner, unchanged to the last random number).
  virtual bool free() const { return false; }

  // A random grasp of `fingers` locations that obeys the rules, from `rng`, into *grasp. False
  // when the rules' attempts found none; *grasp is then empty. The same generator state gives
  // the same grasp and leaves the same state.
  virtual bool Draw(const BasicGraspSurface<Location>& surface, int fingers, Rng& rng,
                    std::vector<Location>* grasp) const = 0;

  // True when every grasp Draw gives obeys the rules. False when Draw checks only their cheap
  // part (a jaw's opening, not its fingers' room): the planner then asks AdmitsGrasp of the draws
  // it keeps, and only of those (the threshold's, a start's), after their Q.
  virtual bool draws_admitted() const { return true; }

  // Whether `grasp`, which obeys the rules, still obeys them with `finger` moved to `candidate`.
  virtual bool Admits(const std::vector<Location>& grasp, int finger,
                      const Location& candidate) const = 0;

  // Whether a whole grasp obeys the rules (what the polish asks of a step).
  virtual bool AdmitsGrasp(const std::vector<Location>& grasp) const = 0;

  // The rules in words, for a message: "every pair of contacts at most 0.03 apart".
  virtual std::string Describe() const = 0;
};

// No rule: Algorithm 1 as the paper has it.
template <typename Location>
class FreeRules final : public GraspRules<Location> {
 public:
  bool free() const override { return true; }
  bool Draw(const BasicGraspSurface<Location>& surface, int fingers, Rng& rng,
            std::vector<Location>* grasp) const override {
    RandomGrasp(surface, fingers, rng, grasp);
    return true;
  }
  bool Admits(const std::vector<Location>&, int, const Location&) const override { return true; }
  bool AdmitsGrasp(const std::vector<Location>&) const override { return true; }
  std::string Describe() const override { return "none"; }
};

// A hand's reach: every pair of contacts at most `max_span` apart (PlannerOptions::max_span).
// A draw places contact 1 uniformly on the surface and each further contact uniformly among the
// points within reach of those before it, by rejection: up to kTriesPerContact uniform points per
// contact, and when one contact finds none the draw starts over, up to kAttempts times. A reach
// so small that this fails is reported by the planner as no admissible grasp.
template <typename Location>
class SpanRules final : public GraspRules<Location> {
 public:
  static constexpr int kTriesPerContact = 1000;
  static constexpr int kAttempts = 10;

  SpanRules(const BasicGraspSurface<Location>& surface, double max_span)
      : surface_(surface), max_span_(max_span) {}

  bool Draw(const BasicGraspSurface<Location>& surface, int fingers, Rng& rng,
            std::vector<Location>* grasp) const override {
    grasp->resize(fingers);
    std::vector<Eigen::Vector3d> positions(fingers);
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      int placed = 0;
      for (; placed < fingers; ++placed) {
        bool within = false;
        for (int t = 0; t < kTriesPerContact && !within; ++t) {
          (*grasp)[placed] = surface.RandomLocation(rng);
          positions[placed] = surface.ContactAt((*grasp)[placed]).p;
          within = true;
          for (int j = 0; j < placed && within; ++j) {
            within = (positions[placed] - positions[j]).norm() <= max_span_;
          }
        }
        if (!within) break;
      }
      if (placed == fingers) return true;
    }
    grasp->clear();
    return false;
  }

  bool Admits(const std::vector<Location>& grasp, int finger,
              const Location& candidate) const override {
    const Eigen::Vector3d p = surface_.ContactAt(candidate).p;
    for (int j = 0; j < static_cast<int>(grasp.size()); ++j) {
      if (j != finger && (surface_.ContactAt(grasp[j]).p - p).norm() > max_span_) return false;
    }
    return true;
  }

  bool AdmitsGrasp(const std::vector<Location>& grasp) const override {
    for (int i = 0; i < static_cast<int>(grasp.size()); ++i) {
      if (!Admits(grasp, i, grasp[i])) return false;
    }
    return true;
  }

  std::string Describe() const override {
    return "every pair of contacts at most " + FormatShortest(max_span_) + " apart";
  }

 private:
  const BasicGraspSurface<Location>& surface_;
  double max_span_;
};

}  // namespace trigrasp::internal

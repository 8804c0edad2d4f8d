#pragma once

// Random grasps and finger orders, from an explicit generator. Internal to the planner.

#include <algorithm>
#include <utility>
#include <vector>

#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/random.h"

namespace trigrasp::internal {

// A uniform random grasp of `fingers` locations, into `grasp` (reusing its storage).
template <typename Location>
void RandomGrasp(const BasicGraspSurface<Location>& surface, int fingers, Rng& rng,
                 std::vector<Location>* grasp) {
  grasp->resize(fingers);
  for (auto& p : *grasp) p = surface.RandomLocation(rng);
}

// A uniform random permutation of 0 .. n-1 (Fisher-Yates on UniformInt).
inline std::vector<int> RandomPermutation(int n, Rng& rng) {
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[UniformInt(rng, i + 1)]);
  return perm;
}

// One round's order of the n fingers (PlannerOptions::finger_order): the given fingers first, the
// others after them in a random permutation. An empty prefix is RandomPermutation(n); a full one
// is fixed and draws nothing.
inline std::vector<int> RoundOrder(const std::vector<int>& prefix, int n, Rng& rng) {
  if (prefix.empty()) return RandomPermutation(n, rng);
  std::vector<int> order = prefix;
  if (static_cast<int>(prefix.size()) == n) return order;
  std::vector<int> rest;
  for (int i = 0; i < n; ++i) {
    if (std::find(prefix.begin(), prefix.end(), i) == prefix.end()) rest.push_back(i);
  }
  for (const int i : RandomPermutation(static_cast<int>(rest.size()), rng)) {
    order.push_back(rest[i]);
  }
  return order;
}

}  // namespace trigrasp::internal

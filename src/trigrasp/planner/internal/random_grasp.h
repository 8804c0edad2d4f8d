#pragma once

// Random grasps and finger orders, from an explicit generator. Internal to the planner.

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

}  // namespace trigrasp::internal

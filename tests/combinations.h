#pragma once

// Brute force for the tests: every k-subset of 0..n-1.

#include <functional>
#include <vector>

namespace trigrasp {
namespace testing_combinations {

// Calls visit(pick) once for each k-subset of {0, ..., n-1}, pick ascending, in lexicographic
// order.
inline void ForEachSubset(int n, int k, const std::function<void(const std::vector<int>&)>& visit) {
  std::vector<int> pick(k);
  std::function<void(int, int)> choose = [&](int from, int depth) {
    if (depth == k) {
      visit(pick);
      return;
    }
    for (int i = from; i < n; ++i) {
      pick[depth] = i;
      choose(i + 1, depth + 1);
    }
  };
  choose(0, 0);
}

}  // namespace testing_combinations
}  // namespace trigrasp

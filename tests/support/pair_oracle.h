// Sphere arrays for the sorted-grid and candidate-pair tests, and their oracle: the brute-force
// candidate pairs, every pair (i < j) of spheres within r_i + r_j + skin, of different clumps
// (or free), with at least one owned sphere.
#pragma once

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "movbed/clump/sorted_grid.h"

namespace movbed::testing {

// Spheres a test fills (centres 3 per sphere, radii, clump of each, -1 free), seen by the
// clump core as a SphereSet whose first n_owned are owned.
struct SphereArrays {
  std::vector<double> x, r;
  std::vector<int> body;
  clump::SphereSet view(int n_owned) const {
    return {x.data(), r.data(), body.data(), static_cast<int>(r.size()), n_owned};
  }
};

inline std::set<std::pair<int, int>> brute_force_pairs(const clump::SphereSet& s, double skin) {
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < s.n; ++i)
    for (int j = i + 1; j < s.n; ++j) {
      if (i >= s.n_owned && j >= s.n_owned) continue;
      if (s.body[i] >= 0 && s.body[i] == s.body[j]) continue;
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(s.x[3 * i + a] - s.x[3 * j + a], 2);
      const double reach = s.radius[i] + s.radius[j] + skin;
      if (d2 < reach * reach) pairs.insert({i, j});
    }
  return pairs;
}

}  // namespace movbed::testing

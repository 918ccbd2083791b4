// Counting sort of indices by key: items grouped by the group they belong to, in compressed
// rows (fix multisphere/pgs: a clump's spheres, for the force sum and for the placement; the
// sorted grid: each pass of its radix sort of Morton codes).
#pragma once

#include <vector>

namespace movbed::clump {

// Items i in [0, n) with key[i] in [0, groups) (a negative key leaves the item out) grouped by
// key, stable: items[start[g] .. start[g + 1]) are group g's, in increasing i.
// No allocation where start and items hold enough already: start[g] serves as group g's fill
// position and is set back after.
inline void group_by_key(const int* key, int n, int groups, std::vector<int>& start,
                         std::vector<int>& items) {
  start.assign(static_cast<std::size_t>(groups) + 1, 0);
  for (int i = 0; i < n; ++i)
    if (key[i] >= 0) ++start[key[i] + 1];
  for (int g = 0; g < groups; ++g) start[g + 1] += start[g];
  items.resize(static_cast<std::size_t>(start[groups]));
  for (int i = 0; i < n; ++i)
    if (key[i] >= 0) items[start[key[i]]++] = i;  // start[g] ends at group g + 1's start
  for (int g = groups; g > 0; --g) start[g] = start[g - 1];
  start[0] = 0;
}

}  // namespace movbed::clump

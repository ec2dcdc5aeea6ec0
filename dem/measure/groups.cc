#include "dem/measure/groups.h"

#include <algorithm>
#include <numeric>

namespace grainflow::dem {

GroupSizes contact_groups(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                          const std::vector<std::uint32_t>& edges) {
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  };
  for (auto k : edges) {
    const auto a = find(first[k]), b = find(second[k]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<long> size(n, 0);
  GroupSizes g;
  for (std::uint32_t i = 0; i < n; ++i) ++size[find(i)];
  for (auto s : size)
    if (s > 0) {
      ++g.groups;
      g.largest = std::max(g.largest, s);
    }
  return g;
}

}  // namespace grainflow::dem

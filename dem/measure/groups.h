// Contact groups: connected components of the contact graph (isolated grains count as groups
// of one). docs/dem.md: mean size N / groups, max size / N.
#pragma once

#include <cstdint>
#include <vector>

namespace grainflow::dem {

struct GroupSizes {
  long groups = 0;
  long largest = 0;
};

/// Components of the graph on n vertices with edges (first[k], second[k]) for k in `edges`.
GroupSizes contact_groups(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                          const std::vector<std::uint32_t>& edges);

}  // namespace grainflow::dem

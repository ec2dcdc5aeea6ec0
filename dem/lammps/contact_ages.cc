#include "dem/lammps/contact_ages.h"

#include <algorithm>
#include <cmath>

namespace grainflow::dem::lammps {

std::uint64_t pair_key(double a, double b) {
  const auto i = std::uint64_t(std::llround(std::min(a, b))), j = std::uint64_t(std::llround(std::max(a, b)));
  return (i << 32) | j;
}

void ContactAges::check(double t, const std::vector<SeenContact>& now, bool count_ended, AgeStatistics* ended) {
  const double mid = first_ ? t : 0.5 * (last_ + t);
  const double unseen_birth = first_ ? (t == 0.0 ? 0.0 : kUnknown) : mid;
  std::unordered_map<std::uint64_t, double> next;
  next.reserve(2 * now.size());
  for (const auto& c : now) {
    const auto it = birth_.find(c.key);
    next[c.key] = it == birth_.end() ? unseen_birth : it->second;
  }
  if (count_ended && ended)
    for (const auto& [key, born] : birth_)
      if (born != kUnknown && !next.count(key)) ended->add(mid - born);
  birth_.swap(next);
  first_ = false;
  last_ = t;
}

void ContactAges::sample(double t, const std::vector<SeenContact>& now, AgeStatistics& live) const {
  for (const auto& c : now) {
    const auto it = birth_.find(c.key);
    if (it != birth_.end() && it->second != kUnknown) live.add(t - it->second, c.normal_force);
  }
}

}  // namespace grainflow::dem::lammps

#include "dem/contact_shell.h"

#include <algorithm>

#include "dem/threads.h"

namespace grainflow::dem {

void ContactShell::refresh(const Particles& p, const LeesEdwardsBox& box, const NeighbourList& list,
                           ContactStore& store, int threads) {
  write_back(store);
  const std::size_t npairs = list.size();
  const int T = std::max(1, threads);
  if (parts_.size() < std::size_t(T)) parts_.resize(std::size_t(T));
  double dmax = 0.0;
  for (double a : p.radius) dmax = std::max(dmax, 2 * a);
  reach_ = dmax + width_;
  int used = 1;
  for_parts(npairs, T, [&](std::size_t k0, std::size_t k1, int t) {
    if (t == 0) used = team_size();
    std::vector<std::uint32_t>& out = parts_[std::size_t(t)].pairs;
    out.clear();
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t i = list.first[k], j = list.second[k];
      Vec3 d = p.x[i] - p.x[j];
      box.minimum_image(d);
      const double r = p.radius[i] + p.radius[j] + width_;
      if (d.squaredNorm() < r * r) out.push_back(std::uint32_t(k));
    }
  });
  pairs_.clear();
  for (int t = 0; t < used; ++t) pairs_.insert(pairs_.end(), parts_[std::size_t(t)].pairs.begin(), parts_[std::size_t(t)].pairs.end());
  const std::size_t m = pairs_.size();
  first_.resize(m), second_.resize(m), active_.resize(m), history_.resize(m);
  threads_ = T;
  for_parts(m, T, [&](std::size_t q0, std::size_t q1, int) {
    for (std::size_t q = q0; q < q1; ++q) {
      const std::uint32_t k = pairs_[q];
      first_[q] = list.first[k], second_[q] = list.second[k];
      active_[q] = store.active[k], history_[q] = store.history[k];
    }
  });
  held_ = true;
  reference_ = p.peculiar_displacement;
  strain_since_refresh = 0.0;
  ++refreshes;
}

void ContactShell::write_back(ContactStore& store) const {
  if (!held_) return;
  for_parts(pairs_.size(), threads_, [&](std::size_t q0, std::size_t q1, int) {
    for (std::size_t q = q0; q < q1; ++q) {
      const std::uint32_t k = pairs_[q];
      store.active[k] = active_[q], store.history[k] = history_[q];
    }
  });
}

PairSet ContactShell::pair_set() {
  return {first_.data(), second_.data(), active_.data(), history_.data(), pairs_.data(), pairs_.size()};
}

}  // namespace grainflow::dem

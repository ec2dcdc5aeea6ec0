// Contact history, one slot per neighbour pair, keyed by the id pair (i < j): creation
// time, the Maxwell force and previous overlap (serial law), the accumulated tangential
// displacement (parallel law with friction). Survives neighbour-list rebuilds (remap) and is
// written to checkpoints.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace grainflow::dem {

struct ContactHistory {
  double t_created = 0.0;
  double normal_force = 0.0;  // serial: force carried by the spring, K x_s (repulsive > 0)
  double overlap_prev = 0.0;  // serial: overlap at the previous force evaluation
  double xi[3] = {0, 0, 0};   // parallel: tangential spring displacement
};

class ContactStore {
 public:
  /// Slots for a new pair list (pairs sorted by key i * n + j); histories of live contacts
  /// of the old list move to their pair in the new one. Both lists must be sorted by key.
  void remap(const std::vector<std::uint64_t>& old_keys, const std::vector<std::uint64_t>& new_keys);
  void resize(std::size_t n) {
    active.assign(n, 0);
    history.assign(n, ContactHistory{});
  }
  std::size_t live() const;

  void write(std::ostream& out) const;
  void read(std::istream& in);

  std::vector<std::uint8_t> active;  // 1 while the pair is in contact
  std::vector<ContactHistory> history;
};

}  // namespace grainflow::dem

// Contact history, one slot per neighbour pair (i < j): creation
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
  /// Slots for a new pair list; histories of live contacts of the old list move to their
  /// pair in the new one. Pairs (first < second) of both lists are sorted by first, then
  /// second; new_slot[i] is the slot that old slot i moved to when the particles were
  /// re-sorted (empty: none moved), n the number of particles.
  void remap(const std::vector<std::uint32_t>& old_first, const std::vector<std::uint32_t>& old_second,
             const std::vector<std::uint32_t>& new_first, const std::vector<std::uint32_t>& new_second,
             const std::vector<std::uint32_t>& new_slot, std::size_t n);
  void resize(std::size_t n) {
    active.assign(n, 0);
    history.assign(n, ContactHistory{});
  }
  std::size_t live() const;

  void write(std::ostream& out) const;
  void read(std::istream& in);

  std::vector<std::uint8_t> active;  // 1 while the pair is in contact
  std::vector<ContactHistory> history;

 private:
  std::vector<std::size_t> row_;  // work space of remap
};

/// The pairs a force evaluation visits and their contact slots, structure of arrays, in the
/// order of the list: the whole list with its store, or the contact shell's compact copy of
/// its part (contact_shell.h), which streams only the bytes of the pairs it visits.
struct PairSet {
  const std::uint32_t* first = nullptr;
  const std::uint32_t* second = nullptr;
  std::uint8_t* active = nullptr;
  ContactHistory* history = nullptr;
  /// Index in the list of each visited pair (null: the visited pairs are the list itself).
  const std::uint32_t* list_index = nullptr;
  std::size_t size = 0;
};

}  // namespace grainflow::dem

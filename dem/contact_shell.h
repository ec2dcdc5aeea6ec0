// The contact shell: the pairs of the Verlet list closer than a_i + a_j + width, refreshed
// from the list (not from the cells) whenever a pair outside it may have closed the width.
// The force loop visits only these pairs. Every pair it leaves out is neither touching nor
// active, and the loop would have skipped such a pair without touching any sum, so the
// forces, the sums and their order are those of the whole list bit for bit; the shell only
// saves the distance tests of the list's far pairs (docs/dem.md, "Threads, memory order and
// skips"). It also holds a compact copy of its pairs and of their contact slots (activity,
// history) while it is valid: the loop then streams about half the bytes per particle it
// would stream through the list's and the store's arrays, where the visited pairs are
// scattered. The store is up to date only after write_back.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/contact_store.h"
#include "dem/lees_edwards_box.h"
#include "dem/neighbour.h"
#include "dem/particles.h"

namespace grainflow::dem {

class ContactShell {
 public:
  /// width <= 0: no shell (the loop visits the whole list).
  explicit ContactShell(double width = 0.0) : width_(width) {}
  bool enabled() const { return width_ > 0; }
  double width() const { return width_; }

  /// Selects the pairs of `list` with minimum-image distance below a_i + a_j + width, on
  /// `threads` threads (the selection does not depend on the count), takes the particles'
  /// peculiar displacements as the new reference and copies the selected pairs' slots of
  /// `store` into the shell. Slots it still holds from the same list are written back first.
  void refresh(const Particles& p, const LeesEdwardsBox& box, const NeighbourList& list, ContactStore& store,
               int threads);
  /// Writes the slots the shell holds back to `store` (nothing if it holds none); it keeps
  /// holding them. Before anything reads the store, and before the list changes.
  void write_back(ContactStore& store) const;
  /// Drops the slots it holds without writing them back (the list or store they came from
  /// is gone); the next refresh copies them from the store again.
  void release() { held_ = false; }
  /// The visited pairs and their slots for the force loop (valid until the next refresh).
  PairSet pair_set();
  /// Same test as the Verlet list's (neighbour.h) with the shell's width and largest pair
  /// radius: `max_displacement` is the largest peculiar displacement since the refresh,
  /// `strain` = int |gamma_dot| dt since the refresh.
  bool needs_refresh(double max_displacement, double strain) const {
    return skin_may_be_closed(max_displacement, strain, reach_, width_);
  }
  /// Peculiar displacement of slot i at the last refresh.
  const Vec3& reference(std::size_t i) const { return reference_[i]; }

  const std::vector<std::uint32_t>& pairs() const { return pairs_; }
  long refreshes = 0;
  double strain_since_refresh = 0.0;

 private:
  double width_ = 0.0;
  double reach_ = 0.0;  // largest a_i + a_j + width of the refresh
  std::vector<std::uint32_t> pairs_;  // ascending indices into the list
  // The compact copy: the pairs' slots i < j, activity and histories, in the order of pairs_.
  std::vector<std::uint32_t> first_, second_;
  std::vector<std::uint8_t> active_;
  std::vector<ContactHistory> history_;
  bool held_ = false;  // the copy is the pairs' state (the store's may be stale)
  int threads_ = 1;
  std::vector<Vec3> reference_;
  struct Part {
    std::vector<std::uint32_t> pairs;
  };
  std::vector<Part> parts_;
};

}  // namespace grainflow::dem

// The contact shell: the pairs of the Verlet list closer than a_i + a_j + width, refreshed
// from the list (not from the cells) whenever a pair outside it may have closed the width.
// The force loop visits only these pairs. Every pair it leaves out is neither touching nor
// active, and the loop would have skipped such a pair without touching any sum, so the
// forces, the sums and their order are those of the whole list bit for bit; the shell only
// saves the distance tests of the list's far pairs (docs/dem.md, "Threads, memory order and
// skips").
#pragma once

#include <cstdint>
#include <vector>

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
  /// `threads` threads (the selection does not depend on the count), and takes the
  /// particles' peculiar displacements as the new reference.
  void refresh(const Particles& p, const LeesEdwardsBox& box, const NeighbourList& list, int threads);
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
  std::vector<Vec3> reference_;
  struct Part {
    std::vector<std::uint32_t> pairs;
  };
  std::vector<Part> parts_;
};

}  // namespace grainflow::dem

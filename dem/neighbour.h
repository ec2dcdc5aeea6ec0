// Verlet list with a skin, built from a cell list in O(N), Lees-Edwards aware: a pair
// (i < j) is listed if the minimum-image distance is below r_list = max diameter + skin.
// The list stays valid while no pair can have closed the skin: the criterion uses the
// particle displacements relative to the streaming profile plus the affine approach
// |strain since build| * r_list of pairs at most r_list apart (docs/dem.md).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/lees_edwards_box.h"
#include "dem/particles.h"

namespace grainflow::dem {

/// A list of the pairs closer than r = d_max + skin at its build may miss a pair now in
/// contact once 2 max |peculiar displacement| + |strain| (r + skin) exceeds the skin: the
/// test of the Verlet list and of the contact shell (contact_shell.h), each with its own r
/// and skin.
inline bool skin_may_be_closed(double max_peculiar_displacement, double strain, double r, double skin) {
  return 2 * max_peculiar_displacement + strain * (r + skin) > skin;
}

class NeighbourList {
 public:
  /// Builds the list on `threads` threads (the list is the same for every thread count).
  void build(const Particles& p, const LeesEdwardsBox& box, double r_list, int threads = 1);
  /// True if the list may have become incomplete: `max_peculiar_displacement` is the largest
  /// displacement relative to the streaming profile since the build, `strain` = int |gamma_dot| dt.
  bool needs_rebuild(double max_peculiar_displacement, double strain) const {
    return skin_may_be_closed(max_peculiar_displacement, strain, r_list_, skin_);
  }

  /// The slots in the order of the cells of size >= cell (x fastest, then y, then z),
  /// stable within a cell: particles re-sorted this way are neighbours in memory too.
  static void spatial_order(const Particles& p, const LeesEdwardsBox& box, double cell, std::vector<std::uint32_t>& order);

  std::size_t size() const { return first.size(); }
  double list_radius() const { return r_list_; }
  double skin() const { return skin_; }
  void set_skin(double s) { skin_ = s; }
  void set_list_radius(double r) { r_list_ = r; }

  std::vector<std::uint32_t> first, second;  // i < j, sorted by i, then j
  long builds = 0;

 private:
  double r_list_ = 0.0, skin_ = 0.0;
  std::vector<int> cell_head_, cell_next_;
  struct Part {  // one thread's pairs and work space
    std::vector<std::uint32_t> first, second, found;
    std::vector<int> stamp;
  };
  std::vector<Part> parts_;
};

}  // namespace grainflow::dem

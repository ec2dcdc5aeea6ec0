// Contact ages from contacts seen at discrete checks (the LAMMPS engine every t_c/5, or the
// snapshots of a LAMMPS `dump local`): a contact is born half way between the check that
// first sees it and the one before, and ends likewise. Contacts already present at the first
// check are born then if it is t = 0 (a fresh start), else their birth is unknown and they
// count neither as live ages nor as lifetimes.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dem/measure/ages.h"

namespace grainflow::dem::lammps {

struct SeenContact {
  std::uint64_t key;    // pair_key of the two atom ids
  double normal_force;  // signed normal force (pair/local `force`)
};

/// The key of the unordered pair of atom ids (ids below 2^32).
std::uint64_t pair_key(double id_a, double id_b);

class ContactAges {
 public:
  /// The contacts at check time t; lifetimes of the contacts that ended since the check
  /// before go to `ended` if `count_ended`.
  void check(double t, const std::vector<SeenContact>& now, bool count_ended, AgeStatistics* ended);
  /// Live-contact ages at t (the contacts of the last check) into `live`.
  void sample(double t, const std::vector<SeenContact>& now, AgeStatistics& live) const;
  std::size_t tracked() const { return birth_.size(); }

 private:
  static constexpr double kUnknown = -1e300;
  std::unordered_map<std::uint64_t, double> birth_;
  bool first_ = true;
  double last_ = 0.0;
};

}  // namespace grainflow::dem::lammps

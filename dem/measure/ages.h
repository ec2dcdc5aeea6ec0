// Histogram of contact ages (live contacts at sample times) or lifetimes (ended contacts),
// on fixed bin edges, with the mean normal force per age bin for live contacts.
#pragma once

#include <algorithm>
#include <iosfwd>
#include <vector>

namespace grainflow::dem {

class AgeStatistics {
 public:
  AgeStatistics() = default;
  explicit AgeStatistics(std::vector<double> edges) : edges_(std::move(edges)), count_(edges_.size(), 0.0), force_(edges_.size(), 0.0) {}

  /// Bin edges for a run with binary contact time t_c and longest age of interest a_max:
  /// width t_c/5 up to 5 t_c (the short-time drop), then widths growing by 5 % per bin
  /// up to a_max; the last bin [a_max, inf) takes the overflow.
  static std::vector<double> default_edges(double t_c, double a_max);

  void add(double age, double normal_force = 0.0) {
    // Last bin is the overflow bin [edges.back(), inf).
    const auto it = std::upper_bound(edges_.begin(), edges_.end(), age);
    const std::size_t b = it == edges_.begin() ? 0 : std::size_t(it - edges_.begin()) - 1;
    count_[b] += 1.0;
    force_[b] += normal_force;
  }
  const std::vector<double>& edges() const { return edges_; }
  const std::vector<double>& counts() const { return count_; }
  const std::vector<double>& force_sums() const { return force_; }
  double total() const {
    double s = 0;
    for (double c : count_) s += c;
    return s;
  }

  void write(std::ostream& out) const;
  void read(std::istream& in);

 private:
  std::vector<double> edges_;  // lower edges; bin b = [edges[b], edges[b+1]) (last: inf)
  std::vector<double> count_, force_;
};

}  // namespace grainflow::dem

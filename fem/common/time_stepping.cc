#include "fem/common/time_stepping.h"

#include <limits>

namespace grainflow::fem {

WallMotion::WallMotion(const BoundarySettings& b) : b_(b) {}

double WallMotion::after(double t) const {
  return b_.wall_speed * shear_rate_at(b_.shape(), std::max(t, 0.0));
}

double WallMotion::before(double t) const {
  if (t <= 0) return b_.initial_steady ? after(0.0) : 0.0;
  return after(std::nextafter(t, -std::numeric_limits<double>::infinity()));
}

std::vector<double> WallMotion::jumps() const {
  std::vector<double> j;
  if (before(0.0) != after(0.0)) j.push_back(0.0);
  if (has_switch(b_.shape()) && b_.switch_time > 0 && b_.switch_time < b_.end_time &&
      before(b_.switch_time) != after(b_.switch_time))
    j.push_back(b_.switch_time);
  return j;
}

}  // namespace grainflow::fem

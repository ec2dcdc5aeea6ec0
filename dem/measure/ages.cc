#include "dem/measure/ages.h"

#include <cmath>
#include <istream>
#include <limits>
#include <ostream>

#include "dem/checkpoint.h"

namespace grainflow::dem {

std::vector<double> AgeStatistics::default_edges(double t_c, double a_max) {
  std::vector<double> e;
  const double w0 = t_c / 5;
  for (int b = 0; b < 25; ++b) e.push_back(b * w0);
  double a = 25 * w0, w = w0;
  while (a < a_max) {
    e.push_back(a);
    w *= 1.05;
    a += w;
  }
  e.push_back(std::max(a_max, a));
  return e;
}

void AgeStatistics::write(std::ostream& out) const {
  write_vector(out, edges_);
  write_vector(out, count_);
  write_vector(out, force_);
}

void AgeStatistics::read(std::istream& in) {
  read_vector(in, edges_);
  read_vector(in, count_);
  read_vector(in, force_);
}

TailEstimate estimate_tail(const AgeStatistics& h, double start) {
  const auto& e = h.edges();
  const auto& c = h.counts();
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  TailEstimate r;
  r.start = start;
  for (std::size_t b = 0; b + 1 < e.size(); ++b) {
    if (e[b] < start || c[b] < 10) continue;
    const double width = e[b + 1] - e[b];
    const double xm = 0.5 * (e[b] + e[b + 1]);
    const double y = std::log(c[b] / width);
    const double w = c[b];  // var(log n) ~ 1/n
    sw += w;
    sx += w * xm;
    sy += w * y;
    sxx += w * xm * xm;
    sxy += w * xm * y;
    ++r.bins;
  }
  if (r.bins < 3) {
    r.tau = std::numeric_limits<double>::quiet_NaN();
    r.sigma = r.tau;
    return r;
  }
  const double det = sw * sxx - sx * sx;
  const double slope = (sw * sxy - sx * sy) / det;
  const double slope_var = sw / det;
  r.tau = -1.0 / slope;
  r.sigma = std::sqrt(slope_var) / (slope * slope);
  return r;
}

}  // namespace grainflow::dem

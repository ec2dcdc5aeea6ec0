#include "dem/measure/ages.h"

#include <cmath>
#include <istream>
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

}  // namespace grainflow::dem

// Mean and standard error of a correlated time series by block averaging: the window is cut
// into `blocks` equal blocks (default 10) and the standard error is the standard deviation
// of the block means over sqrt(blocks). Blocks longer than the correlation time make the
// block means independent; docs/dem.md says how to check that.
#pragma once

#include <cmath>
#include <vector>

namespace grainflow::dem {

struct BlockAverage {
  double mean = NAN, stderr_ = NAN;
  int blocks = 0;
};

inline BlockAverage block_average(const std::vector<double>& x, int blocks = 10) {
  BlockAverage r;
  const std::size_t n = x.size();
  if (n == 0) return r;
  double s = 0;
  for (double v : x) s += v;
  r.mean = s / double(n);
  if (n < std::size_t(2 * blocks)) blocks = int(n / 2);
  if (blocks < 2) return r;
  const std::size_t len = n / std::size_t(blocks);
  std::vector<double> m(std::size_t(blocks), 0.0);
  for (int b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < len; ++k) m[std::size_t(b)] += x[std::size_t(b) * len + k];
    m[std::size_t(b)] /= double(len);
  }
  double mm = 0;
  for (double v : m) mm += v;
  mm /= blocks;
  double var = 0;
  for (double v : m) var += (v - mm) * (v - mm);
  var /= (blocks - 1);
  r.stderr_ = std::sqrt(var / blocks);
  r.blocks = blocks;
  return r;
}

}  // namespace grainflow::dem

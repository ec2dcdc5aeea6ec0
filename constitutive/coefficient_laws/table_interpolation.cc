// Monotone cubic of the `table` law: see table_interpolation.h.
#include "constitutive/coefficient_laws/table_interpolation.h"

#include <algorithm>
#include <cmath>

namespace grainflow::constitutive {
namespace {

double sign(double v) { return (v > 0) - (v < 0); }

/// Steffen's slope at an interior node from the secants s0 (left, width h0) and s1 (right,
/// width h1): the parabola's slope, limited so that the cubics on both sides stay monotone.
double interior_slope(double s0, double h0, double s1, double h1) {
  const double p = (s0 * h1 + s1 * h0) / (h0 + h1);
  return (sign(s0) + sign(s1)) * std::min({std::abs(s0), std::abs(s1), 0.5 * std::abs(p)});
}

/// Steffen's slope at an end node (either end): the parabola through the end and its two
/// neighbours (end secant s0 of width h0, next secant s1 of width h1), limited to [0, 2 s0] in
/// the end secant's direction.
double end_slope(double s0, double h0, double s1, double h1) {
  const double p = s0 * (1 + h0 / (h0 + h1)) - s1 * h0 / (h0 + h1);
  if (p * s0 <= 0) return 0;
  if (std::abs(p) > 2 * std::abs(s0)) return 2 * s0;
  return p;
}

}  // namespace

double interpolate_line(const std::vector<double>& x, const std::vector<double>& y, double t, TableScale scale) {
  const int n = int(x.size());
  if (n == 1) return y[0];
  // The segment [i, i + 1] holding t (an end segment outside the nodes).
  int i = int(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
  i = std::clamp(i, 0, n - 2);
  if (t == x[i]) return y[i];
  if (t == x[i + 1]) return y[i + 1];
  // The segment's variable and the stencil [lo, hi] of nodes that share it.
  const bool log = scale == TableScale::Log ||
                   (scale == TableScale::LogWhereOneSign && y[i] != 0 && sign(y[i]) == sign(y[i + 1]));
  const double s = log ? sign(y[i]) : 1.0;
  auto usable = [&](int k) { return k >= 0 && k < n && (!log || sign(y[k]) == s); };
  auto v = [&](int k) { return log ? std::log(std::abs(y[k])) : y[k]; };
  const int lo = usable(i - 1) ? i - 1 : i, hi = usable(i + 2) ? i + 2 : i + 1;
  auto secant = [&](int k) { return (v(k + 1) - v(k)) / (x[k + 1] - x[k]); };
  auto width = [&](int k) { return x[k + 1] - x[k]; };
  auto slope = [&](int k) {
    if (k > lo && k < hi) return interior_slope(secant(k - 1), width(k - 1), secant(k), width(k));
    if (hi - lo < 2) return secant(lo);  // two nodes: the chord
    return k == lo ? end_slope(secant(k), width(k), secant(k + 1), width(k + 1))
                   : end_slope(secant(k - 1), width(k - 1), secant(k - 2), width(k - 2));
  };
  const double h = width(i), d0 = slope(i), d1 = slope(i + 1);
  double w;
  if (t < x[0]) {
    w = v(0) + d0 * (t - x[0]);  // along the end tangent
  } else if (t > x[n - 1]) {
    w = v(n - 1) + d1 * (t - x[n - 1]);
  } else {
    const double u = (t - x[i]) / h;
    const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
    const double h01 = u * u * (3 - 2 * u), h11 = -u * u * (1 - u);
    w = h00 * v(i) + h10 * h * d0 + h01 * v(i + 1) + h11 * h * d1;
  }
  return log ? s * std::exp(w) : w;
}

}  // namespace grainflow::constitutive

#include "fem/common/transient_refinement.h"

#include <algorithm>
#include <cmath>

namespace grainflow::fem {

namespace {
// kink_cell_size = kKinkSize gap (tolerance / strength)^kKinkExponent, strength the slope of
// gamma_dot at the zero in units of U / gap^2 times |s_p| there in units of the steady
// stress. The exponent 1/2: a kink of strength K held in a cell of size h leaves a stress error
// ~ K h over the cell, a wall-stress error ~ K h^2 (docs/flow.md, "Transient refinement").
constexpr double kKinkSize = 1.0, kKinkExponent = 0.5;
// A zero where the structural stress is below this fraction of the steady stress has no kink
// worth resolving: the oscillating tail of a layer just after a jump of the wall speed (its
// kink 2 |d gamma_dot / dy| |s_p| lasts as long as the layer is thinner than a cell).
constexpr double kNegligibleStress = 1e-2;
// A parent replaces its children only when it is at most kCoarsenSize of the size the zero
// allows and no zero is within kCoarsenDistance of its sizes: between refining (cell > size,
// zero within one cell) and coarsening the mesh keeps what it has.
constexpr double kCoarsenSize = 0.67, kCoarsenDistance = 2.0;

double distance(double x, double a, double b) { return x < a ? a - x : x > b ? x - b : 0.0; }
}  // namespace

std::vector<ShearRateZero> shear_rate_zeros(const std::vector<double>& x, const std::vector<double>& g,
                                            const std::vector<double>& s) {
  std::vector<ShearRateZero> zeros;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if ((g[i] < 0 && g[i + 1] > 0) || (g[i] > 0 && g[i + 1] < 0)) {
      const double dx = x[i + 1] - x[i], dg = g[i + 1] - g[i], f = -g[i] / dg;
      zeros.push_back({x[i] + f * dx, std::abs(dg / dx), std::abs(s[i] + f * (s[i + 1] - s[i]))});
    }
  return zeros;
}

double KinkRefinementRule::kink_cell_size(const ShearRateZero& z) const {
  if (z.stress < kNegligibleStress * stress) return INFINITY;
  const double strength = z.slope * gap / shear_rate * z.stress / stress;
  return kKinkSize * gap * std::pow(tolerance / std::max(strength, 1e-300), kKinkExponent);
}

bool KinkRefinementRule::refine(double a, double b, const std::vector<ShearRateZero>& zeros) const {
  const double h = b - a;
  return std::any_of(zeros.begin(), zeros.end(),
                     [&](const ShearRateZero& z) { return distance(z.x, a, b) < h && h > kink_cell_size(z); });
}

bool KinkRefinementRule::may_coarsen(double a, double b, const std::vector<ShearRateZero>& zeros) const {
  const double h = b - a;
  return std::none_of(zeros.begin(), zeros.end(), [&](const ShearRateZero& z) {
    return distance(z.x, a, b) < kCoarsenDistance * h && h > kCoarsenSize * kink_cell_size(z);
  });
}

}  // namespace grainflow::fem


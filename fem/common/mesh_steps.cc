#include "fem/common/mesh_steps.h"

#include <algorithm>
#include <cmath>

namespace grainflow::fem {

std::vector<double> graded_steps(double a, double b, int cells, double grading, bool toward_a) {
  std::vector<double> s(cells);
  const double q = cells > 1 ? std::pow(grading, 1.0 / (cells - 1)) : 1.0;
  double sum = 0;
  for (int i = 0; i < cells; ++i) sum += (s[i] = std::pow(q, i));
  for (auto& v : s) v *= (b - a) / sum;
  if (!toward_a) std::reverse(s.begin(), s.end());
  return s;
}

std::vector<double> mesh_steps(double a, double b, const DiscretizationSettings& d, bool toward_a) {
  const double grading = d.refinement == Refinement::graded ? d.grading : 1.0;
  if (d.wall_cells <= 0) return graded_steps(a, b, d.cells, grading, toward_a);
  std::vector<double> layer(d.wall_cells);
  double length = 0;
  for (int i = 0; i < d.wall_cells; ++i) length += (layer[i] = d.wall_cell * (b - a) * std::pow(d.wall_ratio, i));
  std::vector<double> s = graded_steps(a, b - length, d.cells - d.wall_cells, grading, true);
  s.insert(s.begin(), layer.begin(), layer.end());
  if (!toward_a) std::reverse(s.begin(), s.end());
  return s;
}

}  // namespace grainflow::fem

#include "fem/common/mesh_steps.h"

#include <algorithm>
#include <cmath>
#include <exception>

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

bool needs_wall_layer(const constitutive::Model& model, double phi, double shear_rate) {
  using constitutive::simple_shear;
  // Relative size of the second differences of the memory operator below which it is affine in
  // the rate: round-off of entries of order 1 is ~1e-16 (a difference Jacobian's ~1e-8, on the
  // safe side); the dense law's is of the order of its relaxation rate.
  constexpr double kAffine = 1e-6;
  try {
    const constitutive::State y = model.steady_state(simple_shear(shear_rate), phi);
    Eigen::MatrixXd J[4];  // d(dy/dt)/dy at -1, 0, 1, 2 times shear_rate
    for (int k = 0; k < 4; ++k)
      model.rate_jacobian(y, simple_shear((k - 1) * shear_rate), constitutive::Mat3::Zero(), J[k]);
    const double scale = (J[1] - J[0]).norm() + (J[2] - J[1]).norm() + (J[3] - J[2]).norm() + J[1].norm();
    const double curvature = std::max((J[0] - 2 * J[1] + J[2]).norm(), (J[1] - 2 * J[2] + J[3]).norm());
    if (!std::isfinite(scale) || !std::isfinite(curvature)) return true;
    return !(curvature <= kAffine * scale);
  } catch (const std::exception&) {
    return true;
  }
}

}  // namespace grainflow::fem

#include "constitutive/coefficient_law.h"

#include <algorithm>
#include <cmath>

namespace grainflow::constitutive {
namespace {

Coefficients combine(const Coefficients& a, const Coefficients& b, double scale) {
  auto d = [&](double x, double y) {
    if (std::isinf(x) && std::isinf(y)) return 0.0;
    return (x - y) * scale;
  };
  return {d(a.c1, b.c1), d(a.c2, b.c2), d(a.c3, b.c3), d(a.c4, b.c4), d(a.tau_p, b.tau_p), d(a.tau_f, b.tau_f)};
}

}  // namespace

Coefficients CoefficientLaw::d_dgamma(double phi, double gamma_eq) const {
  if (gamma_eq <= gamma_min() || gamma_eq <= 0) return Coefficients{0, 0, 0, 0, 0, 0};
  const double h = 1e-6 * gamma_eq;
  const double lo = std::max(gamma_eq - h, gamma_min());
  const double hi = gamma_eq + h;
  return combine(evaluate(phi, hi), evaluate(phi, lo), 1.0 / (hi - lo));
}

Coefficients CoefficientLaw::d_dphi(double phi, double gamma_eq) const {
  if (!depends_on_phi()) return Coefficients{0, 0, 0, 0, 0, 0};
  const double h = 1e-7;
  return combine(evaluate(phi + h, gamma_eq), evaluate(phi - h, gamma_eq), 0.5 / h);
}

std::unique_ptr<CoefficientLaw> create_coefficient_law(const ParameterValues& material) {
  return CoefficientLawRegistry::instance().create(material.text("Coefficient law"), material);
}

}  // namespace grainflow::constitutive

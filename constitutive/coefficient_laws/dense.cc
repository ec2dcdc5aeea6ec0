// `dense`: dense slow flow, tau_p = kappa / gamma_eq (tau_p * gamma_dot -> kappa, seed 001),
// c_i = A_i * gamma_eq^n_i. Everything is evaluated at max(gamma_eq, gamma_min) so that rest
// (after a cessation) is inside the law: tau_p = kappa / gamma_min, a nearly frozen stress.
#include <algorithm>
#include <cmath>

#include "constitutive/coefficient_law.h"
#include "constitutive/coefficient_laws/common_parameters.h"
#include "constitutive/coefficient_laws/dense_slow_flow.h"

namespace grainflow::constitutive {
namespace {

class DenseLaw final : public CoefficientLaw {
 public:
  explicit DenseLaw(const ParameterValues& v)
      : kappa_(v.real("kappa")), gamma_min_(v.real("gamma_min")), tau_f_(v.real("tau_f")) {
    for (int i = 0; i < 4; ++i) {
      A_[i] = v.real("c" + std::to_string(i + 1));
      n_[i] = v.real("n" + std::to_string(i + 1));
    }
    if (!(kappa_ > 0)) throw InputError("Material/dense/kappa must be positive");
    if (!(gamma_min_ > 0)) throw InputError("Material/dense/gamma_min must be positive");
    if (!(tau_f_ > 0)) throw InputError("Material/dense/tau_f must be positive (inf allowed)");
  }

  Coefficients evaluate(double, double gamma_eq) const override {
    const double g = std::max(gamma_eq, gamma_min_);
    Coefficients k;
    double* c[4] = {&k.c1, &k.c2, &k.c3, &k.c4};
    for (int i = 0; i < 4; ++i) *c[i] = A_[i] * power(g, n_[i]);
    k.tau_p = dense_tau_p(kappa_, g);
    k.tau_f = tau_f_;
    return k;
  }

  Coefficients d_dgamma(double, double gamma_eq) const override {
    if (gamma_eq <= gamma_min_) return {0, 0, 0, 0, 0, 0};
    const double g = gamma_eq;
    Coefficients d;
    double* c[4] = {&d.c1, &d.c2, &d.c3, &d.c4};
    for (int i = 0; i < 4; ++i) *c[i] = n_[i] == 0 ? 0.0 : A_[i] * n_[i] * power(g, n_[i] - 1);
    d.tau_p = dense_tau_p_derivative(kappa_, g);
    d.tau_f = 0;
    return d;
  }

  double gamma_min() const override { return gamma_min_; }

 private:
  // g^n for g > 0. The exponents 0 and 1 (constant and linear coefficients, the common case)
  // are exact without std::pow, which was a fifth of a dense-law Couette run.
  static double power(double g, double n) { return n == 0 ? 1.0 : n == 1 ? g : std::pow(g, n); }
  double kappa_, gamma_min_, tau_f_;
  double A_[4], n_[4];
};

std::vector<ParameterSpec> dense_parameters() {
  using K = PatternKind;
  // c1..c4 keep the names (and defaults) of the constant law: they are the prefactors A_i.
  std::vector<ParameterSpec> p;
  const char* units[4] = {"stress/time", "stress", "stress*time", "stress*time"};
  const auto constant = coefficient_parameters();
  for (int i = 1; i <= 4; ++i)
    p.push_back({"c" + std::to_string(i), constant[i - 1].default_value, K::Double, -1e300, 1e300, "",
                 "prefactor A" + std::to_string(i) + " of c" + std::to_string(i) + " = A" + std::to_string(i) +
                     " gamma_eq^n" + std::to_string(i) + " [" + units[i - 1] + " at gamma_eq = 1]"});
  for (int i = 1; i <= 4; ++i)
    p.push_back({"n" + std::to_string(i), "0", K::Double, -10, 10, "",
                 "exponent n" + std::to_string(i) + " of c" + std::to_string(i) + " = A" + std::to_string(i) +
                     " gamma_eq^n" + std::to_string(i) + " [-]"});
  p.push_back({"kappa", "1", K::Double, 0, 1e300, "", "dense-flow constant kappa = tau_p * gamma_eq [-]"});
  p.push_back({"gamma_min", "1e-6", K::Double, 0, 1e300, "",
               "floor of gamma_eq where the law is evaluated (rest) [1/time]"});
  p.push_back(tau_f_parameter());
  return p;
}

}  // namespace

GRAINFLOW_REGISTER(CoefficientLaw, "dense",
                   "tau_p = kappa/max(gamma_eq, gamma_min), c_i = A_i max(gamma_eq, gamma_min)^n_i",
                   dense_parameters(),
                   [](const ParameterValues& v) { return std::unique_ptr<CoefficientLaw>(new DenseLaw(v)); })

}  // namespace grainflow::constitutive

#include "fem_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace grainflow::fem::testing {

std::map<std::string, ParameterValues> scene_sections(const Overrides& overrides) {
  std::map<std::string, ParameterValues> out;
  for (const auto& spec : couette_sections()) {
    ParameterValues v(spec.path);
    for (const auto& e : spec.entries) v.set(e.name, e.default_value);
    out[spec.path] = v;
  }
  for (const auto& [key, value] : overrides) {
    const auto slash = key.find('/');
    const std::string section = key.substr(0, slash), name = key.substr(slash + 1);
    EXPECT_TRUE(out.count(section) && out[section].has(name)) << "unknown key " << key;
    out[section].set(name, value);
  }
  return out;
}

TestScene make_scene(const Overrides& overrides) {
  auto s = scene_sections(overrides);
  TestScene t;
  t.settings = parse_couette_settings_from(s["Geometry"], s["Boundary"], s["Material"], s["Discretization"],
                                           s["Integration"], s["Output"]);
  t.settings.output.progress = false;
  t.model = constitutive::create_model(s["Material"]);
  return t;
}

Overrides jeffreys_material(double eta_s, double G, double tau) {
  auto str = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  const double c4 = 2 * eta_s;
  return {{"Material/Coefficient law", "constant"}, {"Material/c1", "0"}, {"Material/c3", "0"},
          {"Material/c4", str(c4)}, {"Material/c2", str(2 * G + c4 / tau)}, {"Material/tau_p", str(tau)},
          {"Material/tau_f", "inf"}};
}

namespace {
using cd = std::complex<double>;
// exp(A t) of a real 2x2 matrix (Putzer / Cayley-Hamilton): e^{m t}[cosh(s t) I + sinh(s t)/s (A - m I)].
void expm2(const double A[2][2], double t, double E[2][2]) {
  const double m = 0.5 * (A[0][0] + A[1][1]);
  const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
  const cd s = std::sqrt(cd(m * m - det));
  // e^{mt} cosh(st) and e^{mt} sinh(st)/s from e^{(m +- s)t}, which neither overflow nor
  // lose the slow mode when the fast one is stiff.
  const cd ep = std::exp((m + s) * t), em = std::exp((m - s) * t);
  const cd ch = 0.5 * (ep + em);
  const cd sh = std::abs(s * t) > 1e-4 ? (ep - em) / (2.0 * s) : std::exp(m * t) * t * (1.0 + s * s * t * t / 6.0);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) E[i][j] = ((i == j ? ch : cd(0)) + sh * (A[i][j] - (i == j ? m : 0.0))).real();
}
}  // namespace

// Mode n: rho a' = -k (eta_s k a + q), q' = G k a - q/tau, a(0) = 2 U (-1)^n / (n pi), q(0) = 0;
// the homogeneous part carries s_h = G tau (U/H)(1 - e^{-t/tau}) (G t U/H for tau = inf).
double JeffreysStartupSeries::shear_stress(double y, double t) const {
  const double g = U / H;
  double s = eta_s * g + (std::isinf(tau) ? G * g * t : G * tau * g * (1 - std::exp(-t / tau)));
  const double inv_tau = std::isinf(tau) ? 0.0 : 1.0 / tau;
  for (int n = 1; n <= terms; ++n) {
    const double k = n * M_PI / H;
    const double A[2][2] = {{-eta_s * k * k / rho, -k / rho}, {G * k, -inv_tau}};
    double E[2][2];
    expm2(A, t, E);
    const double a0 = 2 * U * (n % 2 ? -1.0 : 1.0) / (n * M_PI);
    const double a = E[0][0] * a0, q = E[1][0] * a0;
    s += (eta_s * k * a + q) * std::cos(k * y);
  }
  return s;
}

double JeffreysStartupSeries::velocity(double y, double t) const {
  double u = U * y / H;
  const double inv_tau = std::isinf(tau) ? 0.0 : 1.0 / tau;
  for (int n = 1; n <= terms; ++n) {
    const double k = n * M_PI / H;
    const double A[2][2] = {{-eta_s * k * k / rho, -k / rho}, {G * k, -inv_tau}};
    double E[2][2];
    expm2(A, t, E);
    u += E[0][0] * 2 * U * (n % 2 ? -1.0 : 1.0) / (n * M_PI) * std::sin(k * y);
  }
  return u;
}

Achieved achieved(const Overrides& o, double first_time, const std::function<double(bool, double)>& exact,
                  const ManufacturedTerms& terms) {
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model, terms);
  Achieved a;
  const double every = scene.settings.output.interval;
  for (const auto& w : r.wall)
    if (w.t >= first_time - 1e-9 && std::abs(w.t / every - std::round(w.t / every)) < 1e-9) {
      a.error = std::max({a.error, std::abs(w.s_upper - exact(true, w.t)), std::abs(w.s_lower - exact(false, w.t))});
      a.estimate = std::max(a.estimate, w.error_estimate);
      ++a.samples;
    }
  a.steps = r.stats.steps;
  a.rejected = r.stats.rejected_steps;
  a.seconds = r.stats.run_seconds;
  return a;
}

}  // namespace grainflow::fem::testing

// Shared helpers of the constitutive tests: models from key=value lists, and the closed-form
// start-up of the co-rotational Jeffreys fluid in simple shear.
#pragma once

#include <cmath>
#include <complex>
#include <map>
#include <string>

#include "constitutive/parameters.h"
#include "constitutive/stress_update.h"
#include "constitutive/zhang_rauenzahn.h"

namespace grainflow::testing {

using namespace grainflow::constitutive;

/// A Material section with defaults overridden by `kv`.
inline ParameterValues material(const std::map<std::string, std::string>& kv) {
  ParameterValues v("Material");
  for (const auto& e : material_section().entries) v.set(e.name, e.default_value);
  for (const auto& [k, val] : kv) v.set(k, val);
  return v;
}

inline std::unique_ptr<Model> jeffreys(double c1, double c2, double c3, double c4, double tau_p, double tau_f) {
  auto s = [](double x) {
    if (std::isinf(x)) return std::string("inf");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return std::string(buf);
  };
  return create_model(material({{"Coefficient law", "constant"}, {"c1", s(c1)}, {"c2", s(c2)}, {"c3", s(c3)},
                                {"c4", s(c4)}, {"tau_p", s(tau_p)}, {"tau_f", s(tau_f)}}));
}

/// Start-up from rest at t = 0 with rate g (constant coefficients). Derivation: with
/// w = s_p + i (a_p - b_p)/2 the xy and xx-yy equations combine into w' = (-r + i g) w + q,
/// q = (c2 - c4 r) g / 2, w(0+) = 0 (the c4 jump puts sigma at c4 D, so sigma_p(0+) = 0);
/// a_p + b_p and c_p relax to 2 (c1 + c3 g^2/4)/r and c1/r. Total stress adds c4 D.
inline Mat3 jeffreys_startup(double c1, double c2, double c3, double c4, double r, double g, double t) {
  const double q = (c2 - c4 * r) * g / 2, den = r * r + g * g, e = std::exp(-r * t);
  const double s = q / den * (r - e * (r * std::cos(g * t) - g * std::sin(g * t)));
  const double v = q / den * (g - e * (r * std::sin(g * t) + g * std::cos(g * t)));
  const double m = 2 * (c1 + c3 * g * g / 4) / r * (1 - e);
  const double c = c1 / r * (1 - e);
  Mat3 S = Mat3::Zero();
  S(0, 0) = m / 2 + v;
  S(1, 1) = m / 2 - v;
  S(2, 2) = c;
  S(0, 1) = S(1, 0) = s + c4 * g / 2;
  return S;
}

inline IntegrationSettings method(const std::string& name, double dt = 1e-2, double tol = 1e-10) {
  IntegrationSettings s;
  s.method = name;
  s.time_step = dt;
  s.tolerance = tol;
  return s;
}

inline double max_rel_diff(const std::vector<PointSample>& a, const std::vector<PointSample>& b, double scale) {
  double e = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) e = std::max(e, (a[i].sigma - b[i].sigma).norm());
  return e / scale;
}

/// One implicit (SDIRK2) step over dt with L linear from L0 to L1, as a finite-element
/// quadrature point takes it; with `tangent`, its consistent tangent.
inline State implicit_step(const Model& model, const State& y0, const Mat3& L0, const Mat3& L1, double dt,
                           Tangent* tangent = nullptr) {
  IntegrationSettings s;
  s.method = "implicit";
  s.time_step = dt;
  auto integrator = create_integrator(s);
  State y = y0;
  const StepOutcome r = update_stress(*integrator, model, y, L0, L1, dt, tangent);
  if (!r.ok) throw NumericalError(r.message);
  return y;
}

/// Largest relative difference between the implicit step's consistent tangent and central
/// differences (h = 1e-5) of the whole step, over the nine components of L_np1.
inline double tangent_fd_error(const Model& model, const State& y0, const Mat3& L0, const Mat3& L1, double dt) {
  Tangent tangent;
  implicit_step(model, y0, L0, L1, dt, &tangent);
  double err = 0;
  for (int k = 0; k < 9; ++k) {
    const double h = 1e-5;
    Mat3 E = Mat3::Zero();
    E(k / 3, k % 3) = h;
    const Vec6 fd = (to_voigt(model.stress(implicit_step(model, y0, L0, L1 + E, dt), L1 + E)) -
                     to_voigt(model.stress(implicit_step(model, y0, L0, L1 - E, dt), L1 - E))) / (2 * h);
    err = std::max(err, (fd - tangent.dsigma_dL.col(k)).norm());
  }
  return err / tangent.dsigma_dL.norm();
}

}  // namespace grainflow::testing

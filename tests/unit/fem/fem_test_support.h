// Scenes for the Couette tests: the defaults of every section with a few keys overridden,
// the model they describe, and the analytic references the tests compare against.
#pragma once

#include <complex>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "constitutive/model.h"
#include "fem/couette.h"

namespace grainflow::fem::testing {

using Overrides = std::map<std::string, std::string>;  // "Section/Key" -> value

/// Every section at its defaults, then the overrides (an unknown key fails the test).
std::map<std::string, ParameterValues> scene_sections(const Overrides& overrides);

struct TestScene {
  CouetteSettings settings;
  std::unique_ptr<constitutive::Model> model;
};
TestScene make_scene(const Overrides& overrides);

/// Linear Jeffreys fluid, sigma_xy = eta_s gamma_dot + s_p, ds_p/dt + s_p/tau = G gamma_dot
/// (Newtonian for G = 0), planar Couette 0 < y < H, rest at t = 0-, top plate at U for t > 0.
/// Separation of variables: u = U y/H + sum_n a_n(t) sin(n pi y/H), each mode a 2x2 linear
/// system in (a_n, q_n) solved by its matrix exponential.
struct JeffreysStartupSeries {
  double H, rho, eta_s, G, tau, U;
  int terms = 20000;
  /// sigma_xy at y (0 <= y <= H) and time t > 0.
  double shear_stress(double y, double t) const;
  double velocity(double y, double t) const;
};

/// c1..c4, tau for the `constant` law giving eta_s and G: c4 = 2 eta_s, c2 = 2 G + c4 / tau.
Overrides jeffreys_material(double eta_s, double G, double tau);

/// An error-controlled run (Discretization/Tolerance) against an exact solution: the largest
/// error of both wall stresses against exact(upper wall?, t) and the largest wall.csv estimate,
/// over the output samples (multiples of Output/Interval) from first_time on.
struct Achieved {
  double error = 0, estimate = 0;
  int samples = 0;
  long steps = 0, rejected = 0;
  double seconds = 0;
};
Achieved achieved(const Overrides& o, double first_time, const std::function<double(bool, double)>& exact,
                  const ManufacturedTerms& terms = {});

}  // namespace grainflow::fem::testing

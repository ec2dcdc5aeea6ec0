// With negligible density the momentum balance forces a uniform shear stress, the flow stays
// homogeneous and the planar scene must reproduce the material-point driver (same model,
// gamma_dot = U/H) on every protocol, including the instantaneous jumps at the switch.
#include <gtest/gtest.h>

#include <cmath>

#include "constitutive/integrators/integrator.h"
#include "constitutive/point_driver/point_driver.h"
#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

struct Case {
  const char* law;
  Overrides material;
};

// Co-rotational Jeffreys at Wi = tau U/H = 1 (normal stresses and the spin coupling are O(1))
// and the dense law with a yield stress (tau_p = kappa/gamma_eq, c4 constant: n4 = 0).
std::vector<Case> cases() {
  return {{"constant",
           {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"}, {"Material/c2", "2"},
            {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"}, {"Material/tau_f", "inf"}}},
          {"dense",
           {{"Material/Coefficient law", "dense"}, {"Material/c1", "-1"}, {"Material/c2", "1"}, {"Material/c3", "0.05"},
            {"Material/c4", "0.1"}, {"Material/kappa", "0.5"}, {"Material/tau_f", "10"},
            {"Material/gamma_min", "1e-6"}}}};
}

// Largest difference of the wall stresses (both walls) and of the normal stresses of the
// final profile from the point driver, relative to the largest |sigma_xy| of the run.
double max_relative_difference(const Case& c, const std::string& protocol, const std::string& initial,
                               double dt = 0.005) {
  Overrides o = c.material;
  o["Material/Density"] = "1e-9";
  o["Boundary/Protocol"] = protocol;
  o["Boundary/Initial state"] = initial;
  o["Boundary/Wall speed"] = "1";
  o["Boundary/Switch time"] = "1";
  o["Boundary/End time"] = "2";
  o["Output/Interval"] = "0.125";
  o["Output/Profiles at"] = "2";
  o["Discretization/Cells"] = "4";
  o["Discretization/Degree"] = "1";
  o["Discretization/Time step"] = std::to_string(dt);
  auto scene = make_scene(o);
  const auto flow = run_couette(scene.settings, *scene.model);

  constitutive::ShearProtocol p;
  p.kind = protocol;
  p.shear_rate = 1.0;
  p.switch_time = 1.0;
  p.end_time = 2.0;
  const auto path = constitutive::make_shear_path(p);
  constitutive::IntegrationSettings is;
  is.method = "auto";  // exact (matrix exponential) for the affine laws
  if (scene.model->state_size() > 8) is.method = "cvode", is.tolerance = 1e-11;  // structured_zr: a reference
  const auto point = constitutive::run_point(
      *scene.model, *path, initial == "steady" ? constitutive::InitialState::steady : constitutive::InitialState::rest,
      0.6, is, 0.125);

  double scale = 0, diff = 0;
  for (const auto& s : point.samples) scale = std::max(scale, std::abs(s.sigma(0, 1)));
  int matched = 0;
  for (const auto& w : flow.wall) {
    if (w.t == 0) continue;
    // The point sample at the same time (the left one at the switch: the flow samples there
    // are the ends of steps arriving at the switch).
    for (const auto& s : point.samples)
      if (std::abs(s.t - w.t) < 1e-9) {
        diff = std::max({diff, std::abs(w.s_lower - s.sigma(0, 1)), std::abs(w.s_upper - s.sigma(0, 1))});
        ++matched;
        break;
      }
  }
  EXPECT_GE(matched, 16) << "too few common sample times";
  const auto& last = point.samples.back().sigma;
  const auto& pr = flow.profiles.back();
  for (std::size_t i = 0; i < pr.x.size(); ++i)
    diff = std::max({diff, std::abs(pr.sxx[i] - last(0, 0)), std::abs(pr.syy[i] - last(1, 1)),
                     std::abs(pr.szz[i] - last(2, 2)), std::abs(pr.sxy[i] - last(0, 1))});
  return diff / scale;
}

// dt = 5e-3; measured differences are 4e-8 .. 2.6e-6 of the peak shear stress (the
// second-order time error of the coupled step, plus the first step after a jump, dt/2^20,
// over which the interior shear rate follows the wall), bound 1e-5.
TEST(PlanarCouette, NegligibleDensityReproducesPointDriverOnEveryProtocol) {
  for (const auto& c : cases())
    for (const std::string protocol : {"startup", "reversal", "cessation"})
      for (const std::string initial : {"rest", "steady"}) {
        if (protocol == "startup" && initial == "steady") continue;
        const double d = max_relative_difference(c, protocol, initial);
        std::printf("%-8s %-9s from %-6s: max relative difference to the point driver %.2e\n", c.law,
                    protocol.c_str(), initial.c_str(), d);
        EXPECT_LT(d, 1e-5) << c.law << " " << protocol << " " << initial;
      }
}

// structured_zr (full law: load-bearing fabric, gated creation and viscous part with its
// floor, misfit exponent) through a reversal and a cessation from the steady state: the
// flow's SDIRK2 step converges to the point driver (CVODE at 1e-11) at second order in dt
// through the reversal, and meets it after the cessation.
TEST(PlanarCouette, StructuredLawConvergesToPointDriverAtSecondOrder) {
  const Case c{"structured",
               {{"Material/Model", "structured_zr"}, {"Material/Coefficient law", "dense"}, {"Material/c1", "-1"},
                {"Material/c2", "1"}, {"Material/c3", "0.05"}, {"Material/c4", "0.1"}, {"Material/kappa", "0.5"},
                {"Material/tau_f", "inf"}, {"Material/gamma_min", "1e-6"}, {"Material/fabric_rate", "5"},
                {"Material/fabric_amplitude", "0.1"}, {"Material/network_build", "5"}, {"Material/network_break", "5"},
                {"Material/network_break_exponent", "2"}, {"Material/network_fabric_rate", "1"},
                {"Material/network_creation_alignment", "1.5"}, {"Material/network_viscous", "2"},
                {"Material/network_alignment", "0.5"}, {"Material/network_viscous_floor", "0.05"}}};
  for (const std::string protocol : {"reversal", "cessation"}) {
    const double d1 = max_relative_difference(c, protocol, "steady", 0.01);
    const double d2 = max_relative_difference(c, protocol, "steady", 0.005);
    std::printf("structured %-9s: difference to the point driver %.2e (dt 0.01), %.2e (dt 0.005), ratio %.2f\n",
                protocol.c_str(), d1, d2, d1 / d2);
    if (protocol == "reversal") {
      // Measured 1.7e-4 -> 4.4e-5: second order, halving dt divides the error by 4 (3..5
      // allows for the higher-order terms).
      EXPECT_LT(d2, 1e-4);
      EXPECT_GT(d1 / d2, 3.0);
      EXPECT_LT(d1 / d2, 5.0);
    } else {
      // After a cessation the rates vanish and the state freezes: what is left (1.5e-6) is the
      // first step after the jump, as for the other laws (bound 1e-5 there).
      EXPECT_LT(d2, 1e-5);
    }
  }
}

}  // namespace
}  // namespace grainflow::fem::testing

// tau_f of dry (parallel) contacts from the decay of sigma_xy after a cessation
// (calibration/tau_f.h): a decay that takes the stress to zero is read as tau_f; a settling of
// a few per cent onto a residual that stays is not (the model's force relaxation leaves no
// residual), and yields a lower bound instead.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "calibration/tau_f.h"

namespace grainflow::calibration {
namespace {

// sigma_xy = 10 until the cessation at t = 40 (samples every 0.2 from t = 30 to 60), then
// s(t) after it, plus uniform noise of amplitude `noise` (a fixed sequence, the DEM's noise).
DemRun cessation(const std::function<double(double)>& after, double noise) {
  std::mt19937 random(4711);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  DemRun r;
  r.protocol.kind = "cessation";
  r.protocol.shear_rate = 0.1;
  r.protocol.switch_time = 40;
  for (int i = 0; i <= 150; ++i) {
    const double t = 30 + 0.2 * i - 4e-4;  // the DEM's sample times sit just before the multiples
    const double ripple = noise * unit(random);
    Vec6 c = Vec6::Zero();
    c[3] = (t < 40 - 1e-9 ? 10.0 : after(t - 40)) + ripple;
    r.stress.t.push_back(t);
    r.stress.gamma_dot.push_back(t < 40 - 1e-9 ? 0.1 : 0.0);
    r.stress.Z.push_back(4.5);
    r.stress.contact.push_back(c);
    r.stress.kinetic.push_back(Vec6::Zero());
    if (t < 40 - 1e-9) r.protocol.switch_index = std::size_t(i) + 1;
  }
  return r;
}

TEST(TauF, DecayToZeroIsTheForceRelaxation) {
  const DemRun r = cessation([](double t) { return 4.0 * std::exp(-t / 6.0); }, 0.1);
  const DecayFit d = fit_cessation_decay(r, StressPart::contact);
  ASSERT_TRUE(d.decays) << "lower bound " << d.lower_bound;
  EXPECT_NEAR(d.T, 6.0, 3 * d.sigma_T);
}

// sigma_xy of a DEM cessation (the demo's seed-003 case, a realisation whose contact normals
// differed at round-off from the shipped engine's; samples every 0.2 after the switch at
// t = 40): after the fast drop it settles from 3.86 to 3.82 and stays. The fit resolves
// T = 0.37 +- 0.03 with an amplitude of 1 % of the stress, which is the packing settling, not
// the force relaxation of the model (that would take the whole stress to zero): read as
// tau_f it gave c4 = -306 and an ill-posed flow. A lower bound instead, and tau_f = inf.
TEST(TauF, SettlingOntoAResidualIsNotAForceRelaxation) {
  static const std::vector<double> after = {
      4.5026, 3.9221, 3.8601, 3.8349, 3.8339, 3.8316, 3.8166, 3.8239, 3.8246, 3.825,
      3.8218, 3.8221, 3.82, 3.825, 3.8185, 3.8212, 3.8195, 3.819, 3.8217, 3.8203,
      3.8198, 3.8195, 3.8199, 3.8193, 3.8202, 3.8196, 3.8213, 3.8191, 3.8201, 3.8183,
      3.8186, 3.8198, 3.82, 3.8217, 3.8195, 3.819, 3.8203, 3.8191, 3.819, 3.8187,
      3.8197, 3.8186, 3.8191, 3.8191, 3.8183, 3.8191, 3.8196, 3.8189, 3.8193, 3.8183,
      3.8185, 3.8185, 3.8179, 3.8189, 3.8191, 3.8188, 3.819, 3.8195, 3.8185, 3.8193,
      3.8195, 3.8187, 3.8189, 3.8187, 3.8182, 3.8188, 3.8185, 3.8193, 3.8183, 3.8193,
      3.8187, 3.8188, 3.8187, 3.8184, 3.8186, 3.8183, 3.8187, 3.8189, 3.819, 3.8186,
      3.8187, 3.8185, 3.8178, 3.8183, 3.8178, 3.8181, 3.8182, 3.8183, 3.8182, 3.8186,
      3.8187, 3.8184, 3.8187, 3.8186, 3.8184, 3.8186, 3.8186, 3.8186, 3.8187, 3.8185,
  };
  const DemRun r = cessation([](double t) { return after[std::size_t(std::lround(t / 0.2)) - 1]; }, 0.0);
  const DecayFit d = fit_cessation_decay(r, StressPart::contact);
  EXPECT_FALSE(d.decays) << "T = " << d.T << " +- " << d.sigma_T;
  EXPECT_GT(d.lower_bound, 1000.0);
}

}  // namespace
}  // namespace grainflow::calibration

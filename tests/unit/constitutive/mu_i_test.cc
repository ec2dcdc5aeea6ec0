// The mu(I) law (constitutive/mu_i.h, docs/model.md "mu(I) law"): the steady stress against
// the closed form, objectivity, the limits gamma_dot = 0 and phi >= phi_max, its keys, and a
// reversal at the material point through every integrator (an instant sign flip of sigma_xy,
// the pressure unchanged: the law has no memory).
#include <gtest/gtest.h>

#include <cmath>

#include "constitutive/mu_i.h"
#include "constitutive/point_driver/point_driver.h"
#include "helpers.h"

namespace grainflow::testing {
namespace {

// Keys away from the defaults so that a key read from the wrong place would show.
const std::map<std::string, std::string> kKeys = {
    {"Model", "mu_i"},      {"mu_s", "0.32"},      {"mu_2", "0.71"},          {"I0", "0.21"},
    {"phi_max", "0.64"},    {"phi_slope", "0.25"}, {"grain_diameter", "1.5"}, {"grain_density", "2.6"},
    {"Volume fraction", "0.6"}};

std::unique_ptr<Model> law(std::map<std::string, std::string> kv = {}) {
  auto keys = kKeys;
  for (const auto& [k, v] : kv) keys[k] = v;
  return create_model(material(keys));
}

// The closed form of docs/model.md: I = (phi_max - phi)/b, p = rho_s (g d / I)^2,
// sigma_xy = mu(I) p, sigma_ii = -p.
TEST(MuI, SteadySimpleShearIsTheClosedForm) {
  const auto m = law();
  const double phi = 0.6, g = 0.37;
  const double I = (0.64 - phi) / 0.25, p = 2.6 * std::pow(g * 1.5 / I, 2);
  const double mu = 0.32 + (0.71 - 0.32) / (1 + 0.21 / I);
  const Mat3 s = m->steady_shear_stress(g, phi);
  // Formula and law do the same arithmetic in a different order: round-off, 1e-13 relative.
  EXPECT_NEAR(s(0, 1), mu * p, 1e-13 * p);
  EXPECT_NEAR(s(1, 0), mu * p, 1e-13 * p);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s(i, i), -p, 1e-13 * p);
  EXPECT_NEAR(s(0, 2), 0, 1e-13 * p);
  // Reversed shear: sigma_xy flips, the pressure does not.
  const Mat3 r = m->steady_shear_stress(-g, phi);
  EXPECT_NEAR(r(0, 1), -mu * p, 1e-13 * p);
  EXPECT_NEAR(r(1, 1), -p, 1e-13 * p);
  // mu(I) passes (mu_s + mu_2)/2 at I = I_0.
  const MuI& mi = dynamic_cast<const MuI&>(*m);
  EXPECT_NEAR(mi.parameters().friction(0.21), 0.5 * (0.32 + 0.71), 1e-15);
  EXPECT_EQ(m->state_size(), 7);
}

// Objectivity: the stress under Q L Q^T is Q sigma Q^T (any rotation, any L with a spin).
TEST(MuI, RotatedVelocityGradientGivesRotatedStress) {
  const auto m = law();
  const State y = m->rest_state(0.6);
  Mat3 L;
  L << 0.1, 0.8, -0.2, 0.05, -0.3, 0.4, 0.3, -0.1, 0.2;  // tr L = 0: phi stays
  const Eigen::AngleAxisd rot(0.9, Eigen::Vector3d(1, 2, -0.5).normalized());
  const Mat3 Q = rot.toRotationMatrix();
  const Mat3 a = Q * m->stress(y, L) * Q.transpose();
  const Mat3 b = m->stress(y, Q * L * Q.transpose());
  EXPECT_LT((a - b).norm(), 1e-12 * a.norm());
  // The deviator lies along dev D with |sigma'| = sqrt(2) mu p (sigma_xy = mu p in simple shear).
  const Kinematics k(L);
  const Mat3 s0 = m->stress(y, L);
  const Mat3 dev = s0 - (s0.trace() / 3) * Mat3::Identity();
  const Mat3 Dd = k.D - (k.D.trace() / 3) * Mat3::Identity();
  EXPECT_LT((dev / dev.norm() - Dd / Dd.norm()).norm(), 1e-12);
}

TEST(MuI, AtRestTheStressIsZeroForEveryPhi) {
  const auto m = law();
  for (const double phi : {0.5, 0.64, 0.7}) {
    const Mat3 s = m->stress(m->rest_state(phi), Mat3::Zero());
    EXPECT_TRUE(s.allFinite());
    EXPECT_EQ(s.norm(), 0.0);
    EXPECT_EQ(m->steady_shear_stress(0.0, phi).norm(), 0.0);
  }
}

TEST(MuI, FlowAtOrAbovePhiMaxIsRefusedNamingBoth) {
  const auto m = law();
  for (const double phi : {0.64, 0.65}) {
    try {
      m->stress(m->rest_state(phi), simple_shear(0.1));
      FAIL() << "phi = " << phi << " flowed";
    } catch (const NumericalError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("phi = " + std::to_string(phi).substr(0, 4)), std::string::npos) << w;
      EXPECT_NE(w.find("phi_max = 0.64"), std::string::npos) << w;
    }
    EXPECT_THROW(m->steady_state(simple_shear(0.1), phi), NumericalError);
  }
  // A scene whose Volume fraction is jammed is refused up front, naming both keys.
  try {
    law({{"Volume fraction", "0.66"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Material/mu_i/phi_max"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Volume fraction"), std::string::npos) << e.what();
  }
}

TEST(MuI, Mu2BelowMuSIsAnInputErrorNamingTheKeys) {
  try {
    law({{"mu_2", "0.2"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Material/mu_i/mu_2"), std::string::npos) << e.what();
  }
}

// The keys are declared in Material/mu_i with their units (docs/model.md lists them).
TEST(MuI, KeysLiveInTheirSubsectionWithUnits) {
  int n = 0;
  for (const auto& e : material_section().entries)
    if (e.subsection == "mu_i") {
      ++n;
      EXPECT_NE(e.doc.find('['), std::string::npos) << e.name << " has no unit";
      EXPECT_LT(e.lower, e.upper) << e.name;
    }
  EXPECT_EQ(n, 7);
}

// A reversal at the material point: before the switch the steady stress, after it sigma_xy
// of the other sign and the same pressure, at once, for every integrator (the law has no
// state to integrate: exact to round-off).
TEST(MuI, ReversalFlipsTheShearStressAtOnce) {
  const auto m = law();
  const double g = 0.2, phi = 0.6;
  const Mat3 s = m->steady_shear_stress(g, phi);
  const ShearProtocol prot{"reversal", g, 1.0, 2.0};
  const auto path = make_shear_path(prot);
  for (const char* name : {"auto", "exact", "implicit", "cvode"}) {
    const PointRun run = run_point(*m, *path, InitialState::rest, phi, method(name), 0.1);
    const ProtocolSummary sum = summarize(run.samples, prot);
    EXPECT_NEAR(sum.steady_sxy, s(0, 1), 1e-12 * s(0, 1)) << name;
    EXPECT_NEAR(sum.jump_sxy, -2 * s(0, 1), 1e-12 * s(0, 1)) << name;
    EXPECT_NEAR(sum.final_sxy, -s(0, 1), 1e-12 * s(0, 1)) << name;
    for (const auto& x : run.samples)
      if (x.t > 0 || x.L.norm() > 0) {
        EXPECT_NEAR(x.sigma(1, 1), s(1, 1), 1e-12 * std::abs(s(1, 1))) << name;
      }
  }
}

// The consistent tangent the Couette solver asks for: d sigma_xy / d L_xy = 2 sigma_xy / g
// (sigma_xy ~ g^2 at fixed phi), from the one integration step of every method.
TEST(MuI, ShearTangentIsTwiceTheSecantForEveryMethod) {
  const auto m = law();
  const double g = 0.3, phi = 0.6;
  const double expect = 2 * m->steady_shear_stress(g, phi)(0, 1) / g;
  for (const char* name : {"exact", "implicit", "cvode"}) {
    auto integrator = create_integrator(method(name, 0.01, 1e-8));
    State y = m->rest_state(phi);
    Tangent t;
    t.columns = Tangent::shear_xy;
    const StepOutcome r = update_stress(*integrator, *m, y, simple_shear(0.25), simple_shear(g), 0.01, &t);
    ASSERT_TRUE(r.ok) << r.message;
    // Central differences of a quadratic: exact up to round-off of the increment (cvode's
    // increment Tolerance^(1/3) = 1e-2.7 relative: rounding ~1e-12 / 1e-3); 1e-6 relative.
    EXPECT_NEAR(t.dsigma_dL(3, 1), expect, 1e-6 * expect) << name;
  }
}

}  // namespace
}  // namespace grainflow::testing

// The parameters.json schema and the `table` coefficient law that reads it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/io.h"
#include "common/parameters.h"
#include "constitutive/coefficient_laws/table.h"
#include "constitutive/coefficient_laws/table_file.h"
#include "constitutive/model.h"
#include "constitutive/steady_shear.h"

namespace grainflow::constitutive {
namespace {

CalibrationPoint point(double phi, double g, double tau_p, double c1, double c2, double c3, double c4) {
  CalibrationPoint p;
  p.phi = phi;
  p.gamma_dot = g;
  p.tau_p = {tau_p, 0.01 * tau_p, "estimate"};
  p.tau_f = {INFINITY, NAN, "lower_bound"};
  p.tau_f_model = INFINITY;
  p.c[0] = {c1, 0.1, "estimate"};
  p.c[1] = {c2, 0.1, "estimate"};
  p.c[2] = {c3, 0.1, "estimate"};
  p.c[3] = {c4, 0.1, "estimate"};
  p.runs = 2;
  return p;
}

ParametersFile two_rate_table() {
  ParametersFile f;
  f.gamma_min = 0.01;
  f.points = {point(0.6, 0.01, 200.0, 1e-3, 2.0, -5.0, 30.0), point(0.6, 1.0, 2.0, 0.1, 2.0, 5.0, 0.3)};
  PowerLaw l;
  l.quantity = "tau_p";
  l.phi = 0.6;
  l.prefactor = 2;
  l.exponent = -1;
  l.sigma_ln_prefactor = 0.01;
  l.sigma_exponent = 0.02;
  l.gamma_lo = 0.01;
  l.gamma_hi = 1;
  l.points = 2;
  f.laws = {l};
  return f;
}

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("grainflow_table_" + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

TEST(ParametersFile, RoundTripKeepsEveryNumberAndInfinity) {
  const std::string dir = temp_dir("roundtrip");
  const ParametersFile f = two_rate_table();
  write_parameters_file(dir + "/parameters.json", f);
  const ParametersFile g = read_parameters_file(dir + "/parameters.json");
  ASSERT_EQ(g.points.size(), 2u);
  EXPECT_EQ(g.version, 1);
  EXPECT_DOUBLE_EQ(g.gamma_min, 0.01);
  EXPECT_DOUBLE_EQ(g.points[0].c[3].value, 30.0);  // exact round trip: JSON keeps 17 digits
  EXPECT_DOUBLE_EQ(g.points[1].tau_p.sigma, 0.02);
  EXPECT_TRUE(std::isinf(g.points[0].tau_f_model));  // "inf" string in JSON
  EXPECT_EQ(g.points[0].tau_f.kind, "lower_bound");
  ASSERT_EQ(g.laws.size(), 1u);
  EXPECT_DOUBLE_EQ(g.laws[0].exponent, -1.0);
}

TEST(ParametersFile, WrongSchemaVersionOrMissingKeyIsNamed) {
  EXPECT_THROW(parameters_from_json(R"({"schema":"other","version":1,"points":[]})", "f.json"), InputError);
  try {
    parameters_from_json(R"({"schema":"grainflow.parameters","version":2,"points":[]})", "f.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 2"), std::string::npos) << e.what();
  }
  try {
    parameters_from_json(
        R"({"schema":"grainflow.parameters","version":1,"points":[{"phi":0.6,"gamma_dot":0.1,"tau_p":1,"c1":0,"c2":1,"c3":0}]})",
        "f.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("f.json"), std::string::npos) << e.what();
  }
}

TEST(TableLaw, ExactAtNodesAndPowerLawBetween) {
  const TableLaw law(two_rate_table(), false, "test");
  const auto a = law.evaluate(0.6, 0.01), b = law.evaluate(0.6, 1.0), m = law.evaluate(0.6, 0.1);
  EXPECT_DOUBLE_EQ(a.c4, 30.0);
  EXPECT_DOUBLE_EQ(b.tau_p, 2.0);
  // Midpoint in ln gamma: tau_p and same-sign c are geometric means (piecewise power law)...
  EXPECT_NEAR(m.tau_p, 20.0, 1e-12);
  EXPECT_NEAR(m.c1, 0.01, 1e-15);
  EXPECT_NEAR(m.c4, 3.0, 1e-12);
  EXPECT_NEAR(m.c2, 2.0, 1e-14);
  // ...and a sign change is interpolated linearly in ln gamma.
  EXPECT_NEAR(m.c3, 0.0, 1e-14);
  EXPECT_TRUE(std::isinf(m.tau_f));
}

TEST(TableLaw, OutsideTheTableIsAnInputErrorUnlessExtrapolating) {
  const TableLaw strict(two_rate_table(), false, "p.json");
  EXPECT_THROW(strict.evaluate(0.6, 2.0), InputError);
  const TableLaw loose(two_rate_table(), true, "p.json");
  // End segment continued: tau_p ~ 1/gamma here, so 2 -> 1.
  EXPECT_NEAR(loose.evaluate(0.6, 2.0).tau_p, 1.0, 1e-12);
  // gamma_min below the table needs Extrapolate.
  ParametersFile f = two_rate_table();
  f.gamma_min = 1e-4;
  EXPECT_THROW(TableLaw(f, false, "p.json"), InputError);
  EXPECT_NEAR(TableLaw(f, true, "p.json").evaluate(0.6, 0.0).tau_p, 2e4, 1e-8);
}

TEST(TableLaw, RestIsTheLawAtGammaMin) {
  const TableLaw law(two_rate_table(), false, "p.json");
  EXPECT_DOUBLE_EQ(law.gamma_min(), 0.01);
  const auto rest = law.evaluate(0.6, 0.0), slow = law.evaluate(0.6, 0.01), below = law.evaluate(0.6, 1e-9);
  EXPECT_DOUBLE_EQ(rest.tau_p, slow.tau_p);
  EXPECT_DOUBLE_EQ(rest.c1, slow.c1);
  EXPECT_DOUBLE_EQ(below.c4, slow.c4);
  // The default rate derivative is zero below gamma_min (frozen law).
  EXPECT_EQ(law.d_dgamma(0.6, 0.0).tau_p, 0.0);
}

TEST(TableLaw, SteadyStressAtANodeIsTheInvertedStress) {
  // A table built by inverting a steady stress gives that stress back through the model.
  const double g = 0.1, tau_p = 5.0;
  SteadyShearStress s{-1.2, -1.5, -1.3, 0.4};
  const auto k = invert_steady_shear(s, g, tau_p, INFINITY);
  ParametersFile f;
  f.gamma_min = g;
  f.points = {point(0.6, g, tau_p, k.c1, k.c2, k.c3, k.c4)};
  const std::string dir = temp_dir("node");
  write_parameters_file(dir + "/parameters.json", f);
  ParameterValues v("Material");
  v.set("Model", "zhang_rauenzahn");
  v.set("Coefficient law", "table");
  v.set("Calibration file", dir + "/parameters.json");
  v.set("Extrapolate", "false");
  const auto model = create_model(v);
  const auto L = simple_shear(g);
  const auto sigma = model->stress(model->steady_state(L, 0.6), L);
  EXPECT_NEAR(sigma(0, 0), s.sxx, 1e-12);
  EXPECT_NEAR(sigma(1, 1), s.syy, 1e-12);
  EXPECT_NEAR(sigma(2, 2), s.szz, 1e-12);
  EXPECT_NEAR(sigma(0, 1), s.sxy, 1e-12);
}

TEST(TableLaw, SingleRateExtrapolatesWithTheDenseLaw) {
  ParametersFile f;
  f.gamma_min = 1e-3;
  f.points = {point(0.6, 0.1, 5.0, 0.2, 1.0, 3.0, 4.0)};
  const TableLaw law(f, true, "p.json");
  const auto k = law.evaluate(0.6, 0.01), rest = law.evaluate(0.6, 0.0);
  // tau_p gamma_eq = kappa = 0.5 (seed 001), c1 tau_p fixed, c2..c4 held.
  EXPECT_NEAR(k.tau_p * 0.01, 0.5, 1e-12);
  EXPECT_NEAR(rest.tau_p, 0.5 / 1e-3, 1e-9);
  EXPECT_NEAR(k.c1 * k.tau_p, 0.2 * 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(k.c2, 1.0);
  EXPECT_DOUBLE_EQ(k.c3, 3.0);
  EXPECT_DOUBLE_EQ(k.c4, 4.0);
}

}  // namespace
TEST(TableLaw, RangeErrorsNameTheVariableAndTheRangeAndEdgesHaveDerivatives) {
  ParametersFile f = two_rate_table();
  ParametersFile g = two_rate_table();
  for (auto& p : g.points) p.phi = 0.62;
  f.points.insert(f.points.end(), g.points.begin(), g.points.end());
  const TableLaw law(f, false, "p.json");
  auto message = [&](double phi, double gamma) {
    try {
      law.evaluate(phi, gamma);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(0.59, 1.0).find("phi = 0.59 is outside the calibrated range [0.6, 0.62]"), std::string::npos)
      << message(0.59, 1.0);
  EXPECT_EQ(message(0.61, 1.0), "");  // inside: no error
  EXPECT_NE(message(0.63, 1.0).find("phi = 0.63 is outside the calibrated range [0.6, 0.62]"), std::string::npos)
      << message(0.63, 1.0);
  EXPECT_NE(message(0.61, 1.5).find("gamma_eq = 1.5 is outside the calibrated range [0.01, 1]"), std::string::npos)
      << message(0.61, 1.5);
  // At a corner of the table the finite-difference probes of the derivatives stay inside the
  // admitted margin (table.h), so a state on the edge is usable.
  EXPECT_NO_THROW(law.d_dphi(0.6, 1.0));
  EXPECT_NO_THROW(law.d_dgamma(0.62, 1.0));
  // ...but the margin is small: 1e-5 in phi is outside.
  EXPECT_THROW(law.evaluate(0.6 - 1e-5, 1.0), InputError);
}

}  // namespace grainflow::constitutive

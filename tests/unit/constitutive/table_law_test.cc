// The parameters.json schema and the `table` coefficient law that reads it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "common/io.h"
#include "common/parameters.h"
#include "constitutive/coefficient_laws/table.h"
#include "constitutive/coefficient_laws/table_file.h"
#include "constitutive/coefficient_laws/table_interpolation.h"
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
  ParametersFile f = two_rate_table();
  f.interpolation_checks = {{"rate", 0.6, 0.1, 2.5, -0.5, 0.04, NAN}};
  write_parameters_file(dir + "/parameters.json", f);
  const ParametersFile g = read_parameters_file(dir + "/parameters.json");
  ASSERT_EQ(g.interpolation_checks.size(), 1u);
  EXPECT_EQ(g.interpolation_checks[0].kind, "rate");
  EXPECT_DOUBLE_EQ(g.interpolation_checks[0].z_p, -0.5);
  EXPECT_TRUE(std::isnan(g.interpolation_checks[0].rel_p));  // null in JSON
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


// A table over phi = 0.57 ... 0.62 (step 0.01) x gamma_dot = 10^(-1 ... 1) (half decades) of a
// state function that dense flow near jamming resembles: every coefficient exponential in phi
// and ln|c| a smooth crossover in ln gamma (its local power-law exponent running from 0 to 1
// over two decades, as the rate index through the transition, docs/map.md).
double crossover(double x) { return 0.5 * (x + std::log(std::cosh(x))); }  // slope 0 -> 1
Coefficients known(double phi, double g) {
  const double e = std::exp(60 * (phi - 0.6)), x = std::log(g);
  Coefficients k;
  k.c1 = -e * std::exp(crossover(x));
  k.c2 = 2 * e * std::exp(crossover(x - 0.5));
  k.c3 = -e * std::exp(0.3 * crossover(x + 1));
  k.c4 = 0.5 * e * std::exp(-crossover(x));
  k.tau_p = 0.4 / g * std::exp(2 * (phi - 0.6));
  return k;
}
std::vector<double> table_phis() { return {0.57, 0.58, 0.59, 0.60, 0.61, 0.62}; }
std::vector<double> table_rates() {
  std::vector<double> g;
  for (int i = -2; i <= 2; ++i) g.push_back(std::pow(10.0, 0.5 * i));
  return g;
}
ParametersFile known_table() {
  ParametersFile f;
  f.gamma_min = 0.1;
  for (double phi : table_phis())
    for (double g : table_rates()) {
      const Coefficients k = known(phi, g);
      f.points.push_back(point(phi, g, k.tau_p, k.c1, k.c2, k.c3, k.c4));
    }
  return f;
}

TEST(TableLaw, ExactAtEveryNodeOfAGrid) {
  const TableLaw law(known_table(), false, "p.json");
  for (const CalibrationPoint& p : known_table().points) {
    const Coefficients k = law.evaluate(p.phi, p.gamma_dot);
    // The stored numbers themselves (no rounding through logarithms).
    EXPECT_EQ(k.c1, p.c[0].value);
    EXPECT_EQ(k.c2, p.c[1].value);
    EXPECT_EQ(k.c3, p.c[2].value);
    EXPECT_EQ(k.c4, p.c[3].value);
    EXPECT_EQ(k.tau_p, p.tau_p.value);
    EXPECT_TRUE(std::isinf(k.tau_f));
  }
}

TEST(TableLaw, MonotoneCubicsBeatTheChordsOnAnExponentialInPhiAndACrossoverInRate) {
  const TableLaw law(known_table(), false, "p.json");
  const ParametersFile f = known_table();
  // The previous rule for comparison: at each phi the chord of ln|c| in ln gamma, then c linear
  // in phi.
  auto chord = [&](double phi, double g) {
    auto row = [&](double ph) {
      const auto rates = table_rates();
      std::size_t i = 0;
      while (i + 2 < rates.size() && g > rates[i + 1]) ++i;
      const Coefficients a = known(ph, rates[i]), b = known(ph, rates[i + 1]);
      const double w = std::log(g / rates[i]) / std::log(rates[i + 1] / rates[i]);
      auto geo = [&](double u, double v) { return (u > 0 ? 1 : -1) * std::exp((1 - w) * std::log(std::abs(u)) + w * std::log(std::abs(v))); };
      return std::array<double, 4>{geo(a.c1, b.c1), geo(a.c2, b.c2), geo(a.c3, b.c3), geo(a.c4, b.c4)};
    };
    const double lo = std::floor(phi * 100 + 1e-9) / 100, wp = (phi - lo) / 0.01;
    const auto a = row(lo), b = row(lo + 0.01);
    std::array<double, 4> c;
    for (int j = 0; j < 4; ++j) c[j] = (1 - wp) * a[j] + wp * b[j];
    return c;
  };
  // Largest relative error of c1 ... c4 at the centres of the cells and midway along their
  // edges.
  double err_new = 0, err_old = 0, ss_new = 0, ss_old = 0;
  int n = 0;
  for (double phi : {0.575, 0.585, 0.595, 0.605, 0.615, 0.58, 0.60})
    for (double lg : {-0.75, -0.25, 0.25, 0.75, -0.5, 0.5}) {
      const double g = std::pow(10.0, lg);
      const Coefficients x = known(phi, g), k = law.evaluate(phi, g);
      const auto o = chord(phi, g);
      const double ex[4] = {x.c1, x.c2, x.c3, x.c4}, kn[4] = {k.c1, k.c2, k.c3, k.c4};
      for (int j = 0; j < 4; ++j) {
        err_new = std::max(err_new, std::abs(kn[j] / ex[j] - 1));
        err_old = std::max(err_old, std::abs(o[j] / ex[j] - 1));
        ss_new += std::pow(kn[j] / ex[j] - 1, 2), ss_old += std::pow(o[j] / ex[j] - 1, 2), ++n;
      }
    }
  // Measured: the chords miss by 13 % at most (5.5 % rms; mostly the convex exponential in
  // phi, which ln|c| follows exactly), the cubics by 2.8 % (0.9 % rms; the crossover in rate, worst
  // in the end segments, where only a one-sided slope is known). Factors 4 and 5 hold with
  // room; each error is far above rounding, so a wrong rule fails.
  const double rms_new = std::sqrt(ss_new / n), rms_old = std::sqrt(ss_old / n);
  EXPECT_LT(err_new, 0.035);
  EXPECT_GT(err_old, 4 * err_new) << err_old << " " << err_new;
  EXPECT_GT(rms_old, 5 * rms_new) << rms_old << " " << rms_new;
}

TEST(TableLaw, CubicsHaveNoOvershootAtAStep) {
  // A coefficient that jumps by 100 between two rates (a jamming step): the interpolant stays
  // inside [1, 100] and monotone, where an unlimited cubic would overshoot.
  const std::vector<double> x = {0, 1, 2, 3, 4, 5}, y = {1, 1, 1, 100, 100, 100};
  double last = 0;
  for (double t = 0; t <= 5; t += 0.01) {
    const double v = interpolate_line(x, y, t, TableScale::Log);
    EXPECT_GE(v, 1 - 1e-12);
    EXPECT_LE(v, 100 + 1e-9);
    EXPECT_GE(v, last - 1e-12) << t;
    last = v;
  }
  // Beyond the nodes: the end tangent (flat here), and the chord for two nodes.
  EXPECT_NEAR(interpolate_line(x, y, 6, TableScale::Log), 100, 1e-9);
  EXPECT_NEAR(interpolate_line({0, 1}, {2, 4}, 2, TableScale::Linear), 6, 1e-12);
  EXPECT_NEAR(interpolate_line({0, 1}, {2, 4}, 2, TableScale::Log), 8, 1e-12);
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

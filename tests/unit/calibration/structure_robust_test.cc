// The structure fit's robustness (issue #14): on synthetic data of the law the held-out
// reversal prediction of the global fit moves by less than 1 NRMS point when the input is
// rounded to six significant digits, the start values move by +-50 %, or the seed of the
// global phase changes; the prediction band of the parameter covariance covers the true
// series at its nominal rate; the identifiability table names what a subset cannot determine.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "calibration/identifiability.h"
#include "calibration/prediction_band.h"
#include "structure_synthetic.h"

namespace grainflow::calibration {
namespace {

constexpr double kZss = 5.5, kNs = 0.01, kNz = 0.05, kNa = 0.003;

double round6(double x) {
  if (x == 0 || !std::isfinite(x)) return x;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5e", x);  // six significant digits
  return std::strtod(buf, nullptr);
}

StructureRun rounded(StructureRun r) {
  for (auto& t : r.t) t = round6(t);
  for (auto& s : r.stress)
    for (int k = 0; k < 6; ++k) s[k] = round6(s[k]);
  for (auto& z : r.Z) z = round6(z);
  for (auto& a : r.fabric)
    for (int k = 0; k < 6; ++k) a[k] = round6(a[k]);
  return r;
}

double nrms_after(const std::vector<double>& m, const std::vector<double>& d, std::size_t k0) {
  double e = 0, s = 0;
  for (std::size_t i = k0; i < d.size(); ++i) e += (m[i] - d[i]) * (m[i] - d[i]), s += d[i] * d[i];
  return std::sqrt(e / s);
}

struct Heldout {
  double sxy, p;
};

// NRMS of sigma_xy and p of the fitted law against the (noisy) held-out reversal, after the switch.
Heldout heldout(const StructureFitResult& fit, const StructureRun& reversal) {
  const auto model = structured_model(fit.material);
  const StructureSeries m = structure_series(*model, reversal, {}, fit.network);
  std::vector<double> ms, ds, mp, dp;
  for (std::size_t i = 0; i < reversal.t.size(); ++i) {
    ms.push_back(m.stress[i][3]), ds.push_back(reversal.stress[i][3]);
    mp.push_back(-(m.stress[i][0] + m.stress[i][1] + m.stress[i][2]) / 3);
    dp.push_back(-(reversal.stress[i][0] + reversal.stress[i][1] + reversal.stress[i][2]) / 3);
  }
  return {nrms_after(ms, ds, reversal.switch_index), nrms_after(mp, dp, reversal.switch_index)};
}

// The law with the load-bearing fabric and gated creation (the keys a reversal needs), so
// that the objective is not a single well.
ParameterValues robust_truth() {
  ParameterValues t = truth_material();
  t.set("network_fabric_rate", "2");
  t.set("network_creation_alignment", "1.5");
  t.set("network_break_exponent", "2");
  t.set("c4", "0.5");
  return t;
}

StructureFitSettings global_settings(const ParameterValues& truth, double start_factor, unsigned seed,
                                     const std::string& method) {
  StructureFitSettings s;
  s.material = truth;
  s.free = {"fabric_rate", "network_build", "network_break", "network_fabric_rate", "network_creation_alignment", "Z_ss"};
  // Start 20-40 % away from the truth, then scaled by start_factor.
  const std::map<std::string, double> start = {{"fabric_rate", 10},         {"network_build", 2},
                                               {"network_break", 8},        {"network_fabric_rate", 2.8},
                                               {"network_creation_alignment", 1}};
  for (const auto& [k, v] : start) s.material.set(k, std::to_string(v * start_factor));
  s.network.Z_ss = 6.5 * start_factor;
  s.stress_noise = kNs, s.Z_noise = kNz, s.fabric_noise = kNa;
  s.search = "global";
  s.global.method = method;
  s.global.seed = seed;
  // The floor of 16 quasi-random starts, the best 4 polished (each polish is a full
  // Levenberg-Marquardt fit: 16 of them made this test take minutes).
  s.global.samples = 16;
  s.global.polished = 4;
  s.global.evaluations = 400;
  s.options.max_iterations = 40;
  return s;
}

void check_stability(const std::string& method) {
  const ParameterValues truth = robust_truth();
  const auto model = structured_model(truth);
  const std::vector<StructureRun> runs = {synthetic(*model, "steady", INFINITY, 4.0, kZss, kNs, kNz, kNa, 31),
                                          synthetic(*model, "cessation", 3.0, 4.0, kZss, kNs, kNz, kNa, 32)};
  const StructureRun reversal = synthetic(*model, "reversal", 3.0, 6.0, kZss, kNs, kNz, kNa, 33);
  const StructureFitResult base = fit_structure(runs, global_settings(truth, 1.0, 1, method));
  const Heldout h0 = heldout(base, reversal);
  std::printf("%s: base held-out NRMS sxy %.4f p %.4f (%d global evaluations, rss %.6g)\n", method.c_str(), h0.sxy, h0.p,
              base.global_evaluations, base.least_squares.rss);
  EXPECT_EQ(base.search_method, method);
  struct Case {
    std::string name;
    std::vector<StructureRun> runs;
    StructureFitSettings settings;
  };
  std::vector<StructureRun> r6;
  for (const auto& r : runs) r6.push_back(rounded(r));
  const std::vector<Case> cases = {{"input rounded to 6 digits", r6, global_settings(truth, 1.0, 1, method)},
                                   {"start values +50 %", runs, global_settings(truth, 1.5, 1, method)},
                                   {"start values -50 %", runs, global_settings(truth, 0.5, 1, method)},
                                   {"seed 2", runs, global_settings(truth, 1.0, 2, method)},
                                   {"seed 7", runs, global_settings(truth, 1.0, 7, method)}};
  for (const auto& c : cases) {
    const StructureFitResult f = fit_structure(c.runs, c.settings);
    const Heldout h = heldout(f, reversal);
    std::printf("  %-26s NRMS sxy %.4f p %.4f (moved %+.4f, %+.4f), rss %.6g\n", c.name.c_str(), h.sxy, h.p,
                h.sxy - h0.sxy, h.p - h0.p, f.least_squares.rss);
    // The criterion: less than 1 NRMS point.
    EXPECT_LT(std::abs(h.sxy - h0.sxy), 0.01) << c.name;
    EXPECT_LT(std::abs(h.p - h0.p), 0.01) << c.name;
  }
}

TEST(StructureFitRobust, HeldOutPredictionIsStableUnderRoundingStartsAndSeedWithHaltonStarts) {
  check_stability("halton");
}

TEST(StructureFitRobust, HeldOutPredictionIsStableUnderRoundingStartsAndSeedWithNlopt) {
  if (!have_nlopt()) GTEST_SKIP() << "grainflow built without NLopt (libnlopt-dev): the halton test covers the fallback";
  check_stability("nlopt");
}

TEST(StructureFitRobust, GlobalSearchFindsTheDeeperOfTwoMinima) {
  // A one-parameter double well in [0, 6], residuals ((p - 1)(p - 4), 0.3 (p - 4)): a
  // shallow minimum near 1 (rss ~0.8) next to the start, the deep one at 4 (rss 0); LM alone
  // stays in the shallow one, the global phase does not.
  LeastSquaresProblem q;
  q.lower = Eigen::VectorXd::Constant(1, 0.0);
  q.upper = Eigen::VectorXd::Constant(1, 6.0);
  q.typical = Eigen::VectorXd::Constant(1, 1.0);
  q.residuals = [](const Eigen::VectorXd& p) {
    Eigen::VectorXd r(2);
    r << (p[0] - 1) * (p[0] - 4), 0.3 * (p[0] - 4);
    return r;
  };
  const Eigen::VectorXd p0 = Eigen::VectorXd::Constant(1, 0.5);
  const LeastSquaresResult local = solve_least_squares(q, p0);
  EXPECT_LT(local.p[0], 2.0);  // the shallow well
  for (const std::string m : {"halton", "nlopt"}) {
    if (m == "nlopt" && !have_nlopt()) continue;
    GlobalSearchOptions o;
    o.method = m;
    const GlobalSearchResult g = global_least_squares(q, p0, o);
    EXPECT_NEAR(g.best.p[0], 4.0, 1e-6) << m;
    EXPECT_LT(g.best.rss, 1e-12) << m;
  }
  // The map of the box: linear for a narrow range, geometric for one spanning decades.
  LeastSquaresProblem wide = q;
  wide.upper[0] = 1000;
  EXPECT_NEAR(from_unit(wide, 0, to_unit(wide, 0, 37.0)), 37.0, 1e-10);
  EXPECT_NEAR(from_unit(wide, 0, 0.5), std::sqrt(1001.0) - 1, 1e-9);  // the geometric midpoint
  EXPECT_NEAR(from_unit(q, 0, 0.5), 3.0, 1e-15);
  // Halton in base 2 and 3: 1/2, 1/3; then 1/4, 2/3.
  const Eigen::VectorXd h1 = halton_point(1, Eigen::VectorXd::Zero(2)), h2 = halton_point(2, Eigen::VectorXd::Zero(2));
  EXPECT_DOUBLE_EQ(h1[0], 0.5);
  EXPECT_DOUBLE_EQ(h1[1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(h2[0], 0.25);
  EXPECT_DOUBLE_EQ(h2[1], 2.0 / 3);
  GlobalSearchOptions bad;
  bad.method = "simplex";
  EXPECT_THROW(global_least_squares(q, p0, bad), InputError);
}

TEST(StructureFitRobust, IdentifiabilityNamesWhatASubsetCannotDetermine) {
  // Rows 0-9 see parameter a only, rows 10-19 see a and b; c is seen by no row.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(20, 3);
  for (int i = 0; i < 20; ++i) J(i, 0) = 1.0;
  for (int i = 10; i < 20; ++i) J(i, 1) = 0.5 * (i - 9);
  RowSubset first{"first", {}}, all{"all", {}};
  for (int i = 0; i < 20; ++i) {
    if (i < 10) first.rows.push_back(i);
    all.rows.push_back(i);
  }
  const Eigen::VectorXd value = Eigen::Vector3d(2.0, 1.0, 1.0), typical = Eigen::Vector3d::Ones();
  const Identifiability id = identifiability(J, 1.0, {"a", "b", "c"}, value, typical, {first, all});
  // From the first rows: var a = 1/10 (the mean of 10 unit-variance samples).
  EXPECT_NEAR(id.sigma(0, 0), std::sqrt(0.1), 1e-12);
  EXPECT_TRUE(std::isinf(id.sigma(1, 0)));
  EXPECT_TRUE(std::isinf(id.sigma(2, 1)));
  EXPECT_TRUE(std::isfinite(id.sigma(1, 1)));
  EXPECT_EQ(undetermined(id, 0, 0.5), (std::vector<std::string>{"b", "c"}));
  EXPECT_EQ(undetermined(id, 1, 0.5), (std::vector<std::string>{"c"}));
  // (J^T J)^-1 of the two-column block by hand: sum 1 = 20, sum x = 27.5, sum x^2 = 96.25.
  const double det = 20 * 96.25 - 27.5 * 27.5;
  EXPECT_NEAR(id.sigma(1, 1), std::sqrt(20 / det), 1e-12);
  EXPECT_NE(identifiability_table(id, 0.5).find("**> 100 %**"), std::string::npos);
}

// The fitted law's sxy and p on the held-out run, as a function of the fitted keys (the
// prediction band's f).
std::function<Eigen::VectorXd(const Eigen::VectorXd&)> held_out_predictor(const StructureFitResult& fit,
                                                                          const StructureRun& reversal) {
  return [&fit, &reversal](const Eigen::VectorXd& q) {
    const std::size_t n = reversal.t.size();
    ParameterValues m = fit.material;
    for (std::size_t j = 0; j < fit.names.size(); ++j) m.set(fit.names[j], std::to_string(q[long(j)]));
    const StructureSeries y = structure_series(*structured_model(m), reversal, {}, fit.network);
    Eigen::VectorXd out(2 * long(n));
    for (std::size_t i = 0; i < n; ++i)
      out[long(i)] = y.stress[i][3], out[long(n + i)] = -(y.stress[i][0] + y.stress[i][1] + y.stress[i][2]) / 3;
    return out;
  };
}

// One replicate of the band tests: start-up and cessation with noise (seeds seed, seed + 1;
// AR(1) correlation per sample), three keys fitted.
StructureFitResult fit_replicate(const constitutive::Model& model, const ParameterValues& truth, double ns, double nz,
                                 double na, unsigned seed, double correlation) {
  const std::vector<StructureRun> runs = {
      synthetic(model, "steady", INFINITY, 4.0, kZss, ns, nz, na, seed, correlation),
      synthetic(model, "cessation", 3.0, 4.0, kZss, ns, nz, na, seed + 1, correlation)};
  StructureFitSettings s;
  s.material = truth;
  s.free = {"fabric_rate", "network_build", "network_break"};
  s.network.Z_ss = kZss;
  s.stress_noise = ns, s.Z_noise = nz, s.fabric_noise = na;
  return fit_structure(runs, s);
}

TEST(StructureFitRobust, PredictionBandCoversTheTrueSeriesAtItsNominalRate) {
  // 24 noise realisations of start-up + cessation; each fit (three keys) gives a covariance,
  // its band on the held-out reversal (sxy and p, noise-free truth) is compared with the truth.
  const ParameterValues truth = truth_material();
  const auto model = structured_model(truth);
  const double ns = 0.02, nz = 0.1, na = 0.006;  // twice the round trip's: visible bands
  StructureRun reversal = synthetic(*model, "reversal", 3.0, 5.0, kZss, 0, 0, 0, 1);
  const StructureSeries exact = structure_series(*model, reversal);
  const std::size_t n = reversal.t.size(), k0 = reversal.switch_index;
  long inside95 = 0, inside68 = 0, total = 0;
  const int replicates = 24;
  for (int rep = 0; rep < replicates; ++rep) {
    const StructureFitResult fit = fit_replicate(*model, truth, ns, nz, na, 100 + 2 * unsigned(rep), 0);
    ASSERT_TRUE(fit.least_squares.converged) << rep;
    const auto predict = held_out_predictor(fit, reversal);
    const PredictionBand b = prediction_band(predict, fit.value, fit.least_squares.covariance);
    for (std::size_t i = k0; i < n; ++i) {
      const double t_sxy = exact.stress[i][3], t_p = -(exact.stress[i][0] + exact.stress[i][1] + exact.stress[i][2]) / 3;
      for (const auto& [c, sd, tv] : {std::tuple{b.center[long(i)], b.sigma[long(i)], t_sxy},
                                      std::tuple{b.center[long(n + i)], b.sigma[long(n + i)], t_p}}) {
        inside95 += std::abs(c - tv) <= 1.96 * sd;
        inside68 += std::abs(c - tv) <= sd;
        ++total;
      }
    }
  }
  const double c95 = double(inside95) / double(total), c68 = double(inside68) / double(total);
  std::printf("band coverage of the true held-out series: %.3f at 1.96 sigma, %.3f at 1 sigma (%d fits)\n", c95, c68,
              replicates);
  // The samples of one curve are strongly correlated, so the effective count is between the
  // 24 fits and the ~1900 samples: with 24 the standard error of a 95 % rate is 0.044, of a
  // 68 % rate 0.095. 0.85 and [0.45, 0.88] are beyond 2 standard errors: a band 1.5 times
  // too narrow (coverage ~0.84 at 1.96) or too wide (0.99) would fail one of them.
  EXPECT_GT(c95, 0.85);
  EXPECT_LT(c95, 1.0);
  EXPECT_GT(c68, 0.45);
  EXPECT_LT(c68, 0.88);
}

// The DEM's noise is correlated from sample to sample; counted as independent, the samples
// give a covariance g times too small. Same fits as above on AR(1) noise with correlation
// 0.7 per sample (g = (1 + 0.7)/(1 - 0.7) = 5.7): the band widened by the residuals' measured
// inefficiency covers the truth at its nominal rate, the unwidened one does not.
TEST(StructureFitRobust, BandWidenedByTheResidualsCorrelationCoversCorrelatedNoise) {
  const ParameterValues truth = truth_material();
  const auto model = structured_model(truth);
  const double ns = 0.02, nz = 0.1, na = 0.006, correlation = 0.7;
  StructureRun reversal = synthetic(*model, "reversal", 3.0, 5.0, kZss, 0, 0, 0, 1);
  const StructureSeries exact = structure_series(*model, reversal);
  const std::size_t n = reversal.t.size(), k0 = reversal.switch_index;
  long inside = 0, inside_independent = 0, total = 0;
  double g_sum = 0;
  const int replicates = 24;
  for (int rep = 0; rep < replicates; ++rep) {
    const StructureFitResult fit = fit_replicate(*model, truth, ns, nz, na, 300 + 2 * unsigned(rep), correlation);
    ASSERT_TRUE(fit.least_squares.converged) << rep;
    g_sum += fit.inefficiency;
    const auto predict = held_out_predictor(fit, reversal);
    const PredictionBand b1 = prediction_band(predict, fit.value, fit.least_squares.covariance);
    PredictionBand b = b1;  // linearised: the covariance g C gives sqrt(g) times the band of C
    b.sigma *= std::sqrt(fit.inefficiency);
    for (std::size_t i = k0; i < n; ++i) {
      const double t_sxy = exact.stress[i][3], t_p = -(exact.stress[i][0] + exact.stress[i][1] + exact.stress[i][2]) / 3;
      for (const auto& [j, tv] : {std::pair{long(i), t_sxy}, std::pair{long(n + i), t_p}}) {
        inside += std::abs(b.center[j] - tv) <= 1.96 * b.sigma[j];
        inside_independent += std::abs(b1.center[j] - tv) <= 1.96 * b1.sigma[j];
        ++total;
      }
    }
  }
  const double c = double(inside) / double(total), c1 = double(inside_independent) / double(total);
  std::printf("mean measured inefficiency %.2f (AR(1): %.2f); 95 %% band coverage %.3f widened, %.3f unwidened\n",
              g_sum / replicates, (1 + correlation) / (1 - correlation), c, c1);
  // Bounds as in the test above (24 fits: standard error 0.044 of a 95 % rate); the unwidened
  // band is sqrt(5.7) = 2.4 times too narrow, its coverage near that of 0.82 sigma (59 %).
  EXPECT_GT(c, 0.85);
  EXPECT_LT(c, 1.0);
  EXPECT_LT(c1, 0.8);
}

}  // namespace
}  // namespace grainflow::calibration

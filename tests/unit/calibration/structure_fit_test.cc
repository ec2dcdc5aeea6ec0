// Round trip of the structured_zr calibration: start-up (from an unjammed rest state,
// zeta = 0.6) and cessation series of stress, Z and fabric made by the law from known
// structure parameters, plus Gaussian noise of known level; the fit must give them back
// within their reported uncertainty, with weighted residuals at the noise level.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "calibration/structure_fit.h"
#include "structure_synthetic.h"

namespace grainflow::calibration {
namespace {

// The noise levels of the synthetic series below (stress, Z, fabric) and their steady Z.
constexpr double kZss = 5.5, kNs = 0.01, kNz = 0.05, kNa = 0.003;

// A start-up to strain 6 (steady after ~3/k_b) and a cessation at strain 4 of `model`, with
// the noise levels above (the cessation's stress and Z noise times `cessation_noise`).
std::vector<StructureRun> startup_and_cessation(const constitutive::Model& model, unsigned seed,
                                                double cessation_noise = 1) {
  return {synthetic(model, "steady", INFINITY, 6.0, kZss, kNs, kNz, kNa, seed),
          synthetic(model, "cessation", 4.0, 5.0, kZss, cessation_noise * kNs, cessation_noise * kNz, kNa, seed + 1)};
}

// Fit settings on `material` at the noise levels the series were made with.
StructureFitSettings at_the_noise(const ParameterValues& material) {
  StructureFitSettings settings;
  settings.material = material;
  settings.network.Z_ss = kZss;
  settings.stress_noise = kNs, settings.Z_noise = kNz, settings.fabric_noise = kNa;
  return settings;
}

TEST(StructureFit, RoundTripRecoversStructureParametersWithinUncertainty) {
  const ParameterValues truth = truth_material();
  const std::vector<StructureRun> runs = startup_and_cessation(*structured_model(truth), 11);
  StructureFitSettings settings = at_the_noise(truth);
  // Start 30-50 % away from the truth.
  settings.material.set("fabric_rate", "9");
  settings.material.set("fabric_amplitude", "0.3");
  settings.material.set("network_build", "1");
  settings.material.set("network_break", "6");
  settings.network.Z_ss = 6.5;
  const StructureFitResult fit = fit_structure(runs, settings);
  ASSERT_TRUE(fit.least_squares.converged) << fit.least_squares.message;
  const std::map<std::string, double> expected = {{"fabric_rate", 15},   {"fabric_amplitude", 0.2}, {"network_build", 1.5},
                                                  {"network_break", 12}, {"Z_ss", kZss}};
  for (std::size_t j = 0; j < fit.names.size(); ++j) {
    const double v = fit.value[j], s = fit.sigma[j], e = expected.at(fit.names[j]);
    std::printf("%-17s %.5g +- %.2g (true %.5g, %.1f sigma)\n", fit.names[j].c_str(), v, s, e, (v - e) / s);
    // Gaussian noise, correct model: the error is N(0, sigma); 4 sigma fails once in 1.6e4.
    // Measured coverage over GRAINFLOW_TEST_SEED = 1..10 (50 estimates): 80 % within 1 sigma,
    // 96 % within 2 sigma, so the reported uncertainties are honest.
    EXPECT_LT(std::abs(v - e), 4 * s) << fit.names[j];
    // The data determine every parameter to better than 10 % (not a free knob).
    EXPECT_LT(s, 0.1 * e) << fit.names[j];
    EXPECT_GT(s, 0.0) << fit.names[j];
  }
  // Weighted residuals are unit Gaussian: the RMS of ~1000 of them is 1 +- 0.03 (5 sigma 0.85-1.15).
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_NEAR(fit.stress_rms[k], 1.0, 0.15) << runs[k].label;
    EXPECT_NEAR(fit.Z_rms[k], 1.0, 0.15) << runs[k].label;
    EXPECT_NEAR(fit.fabric_rms[k], 1.0, 0.15) << runs[k].label;
  }
}

// Search = none scores a law without fitting it: given the keys a fit ended at, it must give
// that fit's residual sum and per-run RMS (the same objective evaluated by another path: the
// fit's own numbers come from its last residual evaluation); with the fit's free list, the
// fit's values unmoved and its uncertainties (the covariance at its end point, computed here
// without a step); with none, no uncertainty; and the true law on its own data scores at the
// noise level.
TEST(StructureFit, ScoringALawWithoutAFitGivesTheFitsObjectiveAtItsKeys) {
  const ParameterValues truth = truth_material();
  const std::vector<StructureRun> runs = startup_and_cessation(*structured_model(truth), 51);
  StructureFitSettings settings = at_the_noise(truth);
  settings.material.set("fabric_rate", "12");
  settings.material.set("network_build", "1.2");
  settings.free = {"fabric_rate", "network_build"};
  const StructureFitResult fit = fit_structure(runs, settings);
  ASSERT_TRUE(fit.least_squares.converged) << fit.least_squares.message;
  StructureFitSettings scoring = settings;
  scoring.material = fit.material;
  scoring.search = "none";
  // With the fit's free keys: its values, not moved, and its covariance. The Jacobian is taken
  // at the same point with the same step on the same residuals (same bytes on any thread
  // count), so only the text round trip of the values (17 digits) separates them.
  const StructureFitResult at_fit = fit_structure(runs, scoring);
  ASSERT_EQ(at_fit.names, fit.names);
  EXPECT_EQ(at_fit.search_method, "none");
  for (long j = 0; j < fit.value.size(); ++j) {
    EXPECT_EQ(at_fit.value[j], fit.value[j]) << fit.names[std::size_t(j)];
    EXPECT_GT(fit.sigma[j], 0) << fit.names[std::size_t(j)];
    EXPECT_NEAR(at_fit.sigma[j], fit.sigma[j], 1e-9 * fit.sigma[j]) << fit.names[std::size_t(j)];
  }
  EXPECT_NEAR(at_fit.least_squares.rss, fit.least_squares.rss, 1e-9 * fit.least_squares.rss);
  EXPECT_NEAR(at_fit.inefficiency, fit.inefficiency, 1e-9 * fit.inefficiency);
  // A key outside the fit's box is scored as given or refused, never moved into the box.
  StructureFitSettings outside = scoring;
  outside.material.set("fabric_rate", "600");
  try {
    fit_structure(runs, outside);
    ADD_FAILURE() << "a free key outside the box was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fabric_rate = 600"), std::string::npos) << e.what();
  }
  outside.free = {"network_build"};
  EXPECT_NO_THROW(fit_structure(runs, outside));
  scoring.free.clear();
  const StructureFitResult scored = fit_structure(runs, scoring);
  EXPECT_TRUE(scored.names.empty());
  EXPECT_EQ(scored.value.size(), 0);
  EXPECT_EQ(scored.search_method, "none");
  EXPECT_NEAR(scored.least_squares.rss, fit.least_squares.rss, 1e-9 * fit.least_squares.rss);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_NEAR(scored.stress_rms[k], fit.stress_rms[k], 1e-9) << runs[k].label;
    EXPECT_NEAR(scored.Z_rms[k], fit.Z_rms[k], 1e-9) << runs[k].label;
    EXPECT_NEAR(scored.fabric_rms[k], fit.fabric_rms[k], 1e-9) << runs[k].label;
  }
  for (const auto& k : {"fabric_rate", "network_build"}) EXPECT_EQ(scored.material.text(k), fit.material.text(k));
  // The truth on its own data: weighted residuals unit Gaussian, RMS 1 +- 0.15 (as the round trip).
  scoring.material = truth;
  const StructureFitResult true_law = fit_structure(runs, scoring);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_NEAR(true_law.stress_rms[k], 1.0, 0.15) << runs[k].label;
    EXPECT_NEAR(true_law.Z_rms[k], 1.0, 0.15) << runs[k].label;
  }
  // The start (20 % off the truth) scores far above the noise: the score is of the keys given.
  scoring.material = settings.material;
  EXPECT_GT(fit_structure(runs, scoring).least_squares.rss, 4 * fit.least_squares.rss);
}

// Reweighting (scale_noise_by_misfit): two runs of the law's own data, the cessation with ten
// times the stress and Z noise of the start-up, both stated at the start-up's levels. After two
// rounds of scaling and fitting again each run's levels are its own noise, so every weighted
// residual RMS is 1 and the cessation's levels are 10 times the start-up's. The levels are RMS
// of n unit Gaussians, relative standard deviation 1/sqrt(2 n): with ~100 samples per run,
// Z (n ~ 100) to 7 %, stress (4 components) to 3.5 %, fabric (3) to 4 %; asserted to about
// 3.5 of those. Without the scaling the cessation's stress RMS is near 10.
TEST(StructureFit, ScalingTheNoiseByTheMisfitRecoversEachRunsOwnNoise) {
  const ParameterValues truth = truth_material();
  std::vector<StructureRun> runs = startup_and_cessation(*structured_model(truth), 41, 10);
  StructureFitSettings settings = at_the_noise(truth);
  settings.material.set("fabric_rate", "12");
  settings.material.set("network_build", "1.2");
  StructureFitResult fit = fit_structure(runs, settings);
  ASSERT_TRUE(fit.least_squares.converged) << fit.least_squares.message;
  EXPECT_GT(fit.stress_rms[1], 5.0);  // the understated noise shows
  const std::vector<NoiseLevels> stated = noise_levels(runs, settings);
  for (int round = 0; round < 2; ++round) {
    scale_noise_by_misfit(runs, stated, settings, fit);
    fit = fit_structure(runs, settings);
    ASSERT_TRUE(fit.least_squares.converged) << fit.least_squares.message;
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_NEAR(fit.stress_rms[k], 1.0, 0.12) << runs[k].label;
    EXPECT_NEAR(fit.Z_rms[k], 1.0, 0.25) << runs[k].label;
    EXPECT_NEAR(fit.fabric_rms[k], 1.0, 0.15) << runs[k].label;
  }
  // The start-up's levels stay at the stated noise or just above it: the stated level is the
  // floor.
  EXPECT_GE(runs[0].stress_noise / kNs, 1.0);
  EXPECT_GE(runs[0].Z_noise / kNz, 1.0);
  EXPECT_NEAR(runs[0].stress_noise / kNs, 1.0, 0.12);
  EXPECT_NEAR(runs[0].Z_noise / kNz, 1.0, 0.25);
  EXPECT_NEAR(runs[1].stress_noise / kNs, 10.0, 1.2);
  EXPECT_NEAR(runs[1].Z_noise / kNz, 10.0, 2.5);
  EXPECT_NEAR(runs[1].fabric_noise / kNa, 1.0, 0.15);
  // A fit of other runs is refused, not applied to the wrong ones.
  std::vector<StructureRun> one = {runs[0]};
  EXPECT_THROW(scale_noise_by_misfit(one, {stated[0]}, settings, fit), std::logic_error);
}

// The fit integrates its runs on the process's threads (calibration/structure_fit.cc): the
// residuals, hence every iterate and the result, are the same bytes on one thread and on two.
TEST(StructureFit, OneAndTwoThreadsGiveTheSameFit) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: the fit runs on one thread";
#else
  const ParameterValues truth = truth_material();
  const auto model = structured_model(truth);
  // 2403 samples: enough for the fit to use its threads (kParallelSamples).
  const std::vector<StructureRun> runs = {synthetic(*model, "steady", INFINITY, 40.0, 5.5, 0.01, 0.05, 0.003, 21),
                                          synthetic(*model, "cessation", 20.0, 40.0, 5.5, 0.01, 0.05, 0.003, 22),
                                          synthetic(*model, "steady", INFINITY, 40.0, 5.5, 0.01, 0.05, 0.003, 23)};
  StructureFitSettings settings;
  settings.material = truth;
  settings.material.set("fabric_rate", "9");
  settings.material.set("network_break", "6");
  settings.free = {"fabric_rate", "network_break"};
  settings.stress_noise = 0.01, settings.Z_noise = 0.05, settings.fabric_noise = 0.003;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const StructureFitResult one = fit_structure(runs, settings);
  omp_set_num_threads(2);
  const StructureFitResult two = fit_structure(runs, settings);
  omp_set_num_threads(threads);
  ASSERT_TRUE(one.least_squares.converged) << one.least_squares.message;
  EXPECT_GT(one.least_squares.iterations, 1);  // several iterates, each one of them the same on both
  for (int j = 0; j < int(one.value.size()); ++j) EXPECT_EQ(one.value[j], two.value[j]) << one.names[j];
  EXPECT_EQ(one.least_squares.rss, two.least_squares.rss);
  EXPECT_EQ(one.stress_rms, two.stress_rms);
  EXPECT_EQ(one.run_rows, two.run_rows);
#endif
}

// A start-up fitted from after its gap closing (Structure/Gap closing strain): the law starts
// in the measured state there, the viscous part of the measured stress taken off before the
// rest is the structural stress. On noise-free data of the law itself (a network-borne viscous
// part and a rigidity threshold, so that neither is 1) the series from there is the law's own
// series continued, to round-off; counting the viscous part as structure (the start from
// rest's rule) is off by v c4 D at once.
TEST(StructureFit, AStartAfterTheGapClosingContinuesTheLawFromTheMeasuredState) {
  ParameterValues truth = truth_material();
  truth.set("c4", "0.5");
  truth.set("network_viscous", "2");
  truth.set("network_rigidity", "0.3");
  const double Z_ss = 5.5;
  const auto model = structured_model(truth);
  // The law's series from its rest state (no noise): the data.
  StructureRun full = synthetic(*model, "steady", INFINITY, 3.0, Z_ss, 0, 0, 0, 31);
  full.measured_start = true;  // as the study sets it for a start-up
  NetworkScale scale;
  scale.Z_ss = Z_ss;

  StructureRun cut = full;
  start_after_gap_closing(cut, 0.5);  // samples every 0.05 at g = 1: from the 11th on
  ASSERT_EQ(cut.t.size(), full.t.size() - 10);
  EXPECT_DOUBLE_EQ(cut.t.front(), 0.5);
  EXPECT_DOUBLE_EQ(cut.protocol.t0, 0.5);
  EXPECT_EQ(cut.switch_index, cut.t.size());
  EXPECT_TRUE(cut.sheared_start);
  const StructureSeries restarted = structure_series(*model, cut, {}, scale);
  double worst = 0;
  for (std::size_t i = 0; i < cut.t.size(); ++i)
    worst = std::max(worst, (restarted.stress[i] - full.stress[i + 10]).norm() / full.stress[i + 10].norm());
  // The implicit integrator takes the same steps over each sample interval in both: what is
  // left is the round-off of sp = (sigma - v c4 D)/h (measured: 1e-15).
  std::printf("restart after the gap closing: largest relative difference %.2g\n", worst);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT((restarted.stress.front() - cut.stress.front()).norm(), 1e-12 * cut.stress.front().norm());

  StructureRun unsheared = cut;
  unsheared.sheared_start = false;
  const StructureSeries wrong = structure_series(*model, unsheared, {}, scale);
  EXPECT_GT((wrong.stress.front() - cut.stress.front()).norm(), 1e-3 * cut.stress.front().norm());

  // Left as they are: a jammed packing, a restart branch, gap strain 0.
  for (const std::string what : {"jammed", "steady start", "zero"}) {
    StructureRun r = full;
    if (what == "jammed") r.preparation = "jammed";
    if (what == "steady start") r.steady_start = true;
    start_after_gap_closing(r, what == "zero" ? 0.0 : 0.5);
    EXPECT_EQ(r.t.size(), full.t.size()) << what;
    EXPECT_FALSE(r.sheared_start) << what;
  }
  // A gap strain past the switch leaves nothing to start from: an error naming the key.
  StructureRun reversal = synthetic(*model, "reversal", 1.0, 2.0, Z_ss, 0, 0, 0, 32);
  reversal.measured_start = true;
  try {
    start_after_gap_closing(reversal, 1.5);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Gap closing strain"), std::string::npos) << e.what();
  }
}

// Branches of one parent hold its start-up byte for byte: those samples count once. Two
// branches that share their samples up to the switch: the second is fitted from its switch
// on. A run listed twice adds nothing to the fit: the same values and intervals as the run
// alone (counted twice, the intervals shrink by 1/sqrt 2 as if it were a second measurement).
TEST(StructureFit, SamplesThatBranchesShareCountOnce) {
  const ParameterValues truth = truth_material();
  const auto model = structured_model(truth);
  const double Z_ss = 5.5, ns = 0.01, nz = 0.05, na = 0.003;
  std::vector<StructureRun> branches = {synthetic(*model, "cessation", 3.0, 5.0, Z_ss, ns, nz, na, 41),
                                        synthetic(*model, "reversal", 3.0, 5.0, Z_ss, ns, nz, na, 42)};
  const std::size_t k = branches[0].switch_index;
  ASSERT_EQ(k, branches[1].switch_index);
  for (std::size_t i = 0; i < k; ++i)  // the parent's samples, in both
    branches[1].stress[i] = branches[0].stress[i], branches[1].Z[i] = branches[0].Z[i],
    branches[1].fabric[i] = branches[0].fabric[i];
  count_shared_samples_once(branches);
  EXPECT_EQ(branches[0].fitted_from, 0u);
  EXPECT_EQ(branches[1].fitted_from, k);

  StructureFitSettings settings;
  settings.material = truth;
  settings.material.set("fabric_rate", "9");
  settings.material.set("network_break", "6");
  settings.free = {"fabric_rate", "network_break"};
  settings.network.Z_ss = Z_ss;
  settings.stress_noise = ns, settings.Z_noise = nz, settings.fabric_noise = na;
  const StructureRun run = synthetic(*model, "steady", INFINITY, 4.0, Z_ss, ns, nz, na, 43);
  const StructureFitResult alone = fit_structure({run}, settings);
  std::vector<StructureRun> twice = {run, run};
  const StructureFitResult counted_twice = fit_structure(twice, settings);
  count_shared_samples_once(twice);
  EXPECT_EQ(twice[1].fitted_from, run.t.size());
  const StructureFitResult once = fit_structure(twice, settings);
  ASSERT_TRUE(alone.least_squares.converged) << alone.least_squares.message;
  for (Eigen::Index j = 0; j < alone.value.size(); ++j) {
    EXPECT_EQ(once.value[j], alone.value[j]) << alone.names[j];
    EXPECT_EQ(once.sigma[j], alone.sigma[j]) << alone.names[j];
    EXPECT_NEAR(counted_twice.sigma[j] / alone.sigma[j], 1 / std::sqrt(2.0), 0.02) << alone.names[j];
  }
  EXPECT_TRUE(once.run_rows[1].empty());
}

TEST(StructureFit, RejectsRunsWithSeriesOfDifferentLengths) {
  StructureRun r;
  r.label = "bad";
  r.t = {0, 1, 2};
  r.stress.assign(3, Vec6::Zero());
  r.Z = {1, 2};
  StructureFitSettings settings;
  settings.material = truth_material();
  EXPECT_THROW(fit_structure({r}, settings), InputError);
}

}  // namespace
}  // namespace grainflow::calibration

namespace grainflow::calibration {
namespace {

// The keys that act mostly while the fabric is anti-aligned with the compression (the
// load-bearing fabric's rate, gated creation, gated viscous part, misfit exponent) are
// recovered when a reversal is in the objective; start-up and cessation alone determine the
// load-bearing fabric and the misfit exponent ~10 times and the gated creation ~2.5 times
// less well (examples/structure/, studies B1 and A2, on the DEM).
TEST(StructureFit, ReversalKeysNeedAReversalInTheObjective) {
  ParameterValues truth = truth_material();
  const std::map<std::string, double> reversal_keys = {{"network_fabric_rate", 2.0},
                                                       {"network_creation_alignment", 1.5},
                                                       {"network_viscous", 2.0},
                                                       {"network_alignment", 1.0},
                                                       {"network_break_exponent", 2.0}};
  for (const auto& [k, v] : reversal_keys) truth.set(k, std::to_string(v));
  // A viscous part of the DEM's weight (c4 g / 2 a large share of sigma_xy), so that its
  // gating keys matter.
  truth.set("c4", "0.5");
  const double Z_ss = 5.5, ns = 0.01, nz = 0.05, na = 0.003;
  const auto model = structured_model(truth);
  std::vector<StructureRun> runs = {synthetic(*model, "steady", INFINITY, 5.0, Z_ss, ns, nz, na, 21),
                                    synthetic(*model, "cessation", 4.0, 5.0, Z_ss, ns, nz, na, 22)};
  const StructureRun reversal = synthetic(*model, "reversal", 4.0, 7.0, Z_ss, ns, nz, na, 23);
  StructureFitSettings settings;
  settings.material = truth;
  settings.network.Z_ss = Z_ss;
  settings.stress_noise = ns;
  settings.Z_noise = nz;
  settings.fabric_noise = na;
  settings.free = {"fabric_rate", "network_build", "network_break"};
  // Start 25-40 % away from the truth.
  settings.material.set("network_fabric_rate", "2.8");
  settings.material.set("network_creation_alignment", "1");
  settings.material.set("network_viscous", "1.4");
  settings.material.set("network_alignment", "0.6");
  settings.material.set("network_break_exponent", "1.5");
  settings.material.set("network_build", "2");
  for (const auto& [k, v] : reversal_keys) settings.free.push_back(k);

  auto sigma_of = [](const StructureFitResult& f, const std::string& name) -> double {
    for (std::size_t j = 0; j < f.names.size(); ++j)
      if (f.names[j] == name) return f.sigma[j];
    return NAN;
  };
  const StructureFitResult without = fit_structure(runs, settings);
  runs.push_back(reversal);
  const StructureFitResult with = fit_structure(runs, settings);
  ASSERT_TRUE(with.least_squares.converged) << with.least_squares.message;
  for (std::size_t j = 0; j < with.names.size(); ++j) {
    const std::string& n = with.names[j];
    const double v = with.value[j], s = with.sigma[j], e = n == "fabric_rate" ? 15.0
                                                          : n == "network_build" ? 1.5
                                                          : n == "network_break" ? 12.0
                                                                                 : reversal_keys.at(n);
    std::printf("%-27s with reversal %.4g +- %.2g (true %.4g); without: %.4g +- %.2g\n", n.c_str(), v, s, e,
                without.value[j], sigma_of(without, n));
    // Gaussian noise, correct model: 4 sigma fails once in 1.6e4 per key.
    EXPECT_LT(std::abs(v - e), 4 * s) << n;
    // Measured: 0.4-15 % (the viscous alignment exponent the least determined).
    EXPECT_LT(s, 0.2 * e) << n;
  }
  // Measured ratios of the uncertainties without / with the reversal: 8, 10 and 2.5.
  EXPECT_GT(sigma_of(without, "network_fabric_rate"), 5 * sigma_of(with, "network_fabric_rate"));
  EXPECT_GT(sigma_of(without, "network_break_exponent"), 5 * sigma_of(with, "network_break_exponent"));
  EXPECT_GT(sigma_of(without, "network_creation_alignment"), 2 * sigma_of(with, "network_creation_alignment"));
}

}  // namespace
}  // namespace grainflow::calibration

// The structure-law study of a calibration (issue #7, docs/structure.md): after the ZR
// calibration, the structured_zr law (same coefficient law) is fitted to the start-up,
// steady and cessation runs with Z and the fabric in the objective, and both laws are
// compared with the held-out reversal runs on sigma_xy, p, Z and the fabric. Runs of one
// protocol at one state with the same sample times (several seeds) are averaged first: a
// single small DEM run fluctuates by ~30 % of its stress, an average of n runs by 1/sqrt n.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "app/calibrate/pipeline.h"
#include "calibration/structure_fit.h"
#include "common/parameters.h"

namespace grainflow::calibration {

/// subsection Structure of a calibration scene.
SectionSpec structure_section();

struct StructureStudySettings {
  bool enabled = false;
  std::vector<std::string> free;
  ParameterValues start{"Material"};  // starting values of the structured_zr keys
  double Z_offset = 0;                // starting (or fixed) Z_offset
  std::string method = "cvode";
  bool fit_reversal = false;  // diagnostic: reversal runs in the objective
  int starts = 3;             // least-squares starts of the local search (StructureFitSettings::starts)
  double time_step = 0.05;
  std::string search = "global";  // global (calibration/global_search) | local
  GlobalSearchOptions global;
  /// Keys whose one-sigma interval from the whole objective exceeds this fraction of their
  /// size are not determined by the data: fixed at their start values and the fit redone.
  double determined = 0.5;
  bool fix_undetermined = true;
  double metric_strain = 3;  // the held-out metrics are over reversed strain 0..metric_strain
  int iterations = 100;      // LM iterations of the final polish per restart (LeastSquaresOptions)
  double gap_strain = 0;     // start-ups below jamming start at this strain (start_after_gap_closing)
  int reweightings = 0;      // polishes after scale_noise_by_misfit (calibration/structure_fit.h)
};
StructureStudySettings structure_settings(const ParameterValues& section);

/// Samples-wise mean of runs with identical times and protocol; the label says how many.
/// Stress over all runs, Z and the fabric over the runs that have them (fabric optional per run).
StructureRun ensemble_mean(const std::vector<StructureRun>& runs);
/// The runs with their replicas averaged: runs with the same non-empty replica key
/// (DemRun::replica_key) and the same sample times become one ensemble mean; every other run
/// stays alone (docs/calibration.md, "Replicas").
std::vector<StructureRun> average_replicas(const std::vector<StructureRun>& runs);

/// The numbers that characterise a reversal (strains are reversed strains |gamma_dot| (t - t_s)).
struct ReversalMetrics {
  double nrms_sxy = NAN, nrms_p = NAN, nrms_Z = NAN;  // against the DEM, after the switch
  /// Excess over the DEM's noise floor, sqrt(max(0, NRMS^2 - floor^2)).
  double excess_sxy = NAN, excess_p = NAN;
  double zero_crossing_strain = NAN;                  // first sign change of sigma_xy
  double p_min_ratio = NAN, p_min_strain = NAN;       // depth (p_min/p_ss) and timing
  double Z_min_ratio = NAN, Z_min_strain = NAN;
  double p_rebuild90_strain = NAN, Z_rebuild90_strain = NAN;  // back to min + 0.9 (ss - min)
  double fabric_flip_strain = NAN;  // principal angle first changes sign
  double fabric_dip = NAN;          // min |dev A| / its value before the switch
};

struct ComparisonSeries {
  std::string name;
  std::vector<double> sxy, p, Z, fabric_magnitude, fabric_angle;  // empty Z/fabric: not predicted
  ReversalMetrics metrics;
  /// One sigma of sxy and p from the parameter covariance (empty: no band).
  std::vector<double> band_sxy, band_p;
};

struct ReversalComparison {
  std::string label;
  double switch_time = 0, shear_rate = 0;
  std::vector<double> t;
  std::vector<ComparisonSeries> series;  // DEM first
  /// NRMS a perfect deterministic model would score against this (averaged) DEM series:
  /// the per-sample standard deviation over the 20 % of the time before the switch over
  /// the RMS after it (sigma_xy, p, Z).
  double floor_sxy = NAN, floor_p = NAN, floor_Z = NAN;
  /// Reversed strain up to which NRMS, floor and excess are taken (all samples: infinite).
  double metric_strain = INFINITY;
  /// Fraction of the DEM samples after the switch inside the 95 % band of the law
  /// (parameter band alone, and with the DEM's per-sample scatter added); the band is that of
  /// the covariance widened by the residuals' correlation (StructureFitResult::inefficiency),
  /// the *_independent ones that of the samples counted as independent.
  double inside_sxy = NAN, inside_p = NAN, inside_noise_sxy = NAN, inside_noise_p = NAN;
  double inside_independent_sxy = NAN, inside_independent_p = NAN;
  double inefficiency = NAN;
};

/// A model along the DEM run's protocol, as ComparisonSeries (Z = scale.Z(zeta) where the
/// model has a network, else empty).
ComparisonSeries model_series(const std::string& name, const constitutive::Model& model, const StructureRun& run,
                              const NetworkScale& scale, const StructureIntegration& integration);
ComparisonSeries dem_series(const StructureRun& run);
/// Fills the metrics of every series of c (NRMS against c.series[0], the DEM).
void compute_metrics(ReversalComparison& c, std::size_t switch_index);

/// The dip of a fitted turn of the shear direction (DEM only): the minima of Z and p over
/// their steady values before the turn (5-sample running means, as in the comparison), and
/// the rigidity threshold they imply if the network carries stress only above zeta_c
/// (docs/structure.md, network_rigidity): p_min/p_ss = (Z_min/Z_ss - zeta_c)/(1 - zeta_c).
struct TurnDip {
  std::string label;
  double angle = NAN, Z_min = NAN, p_min = NAN;
  double zeta_c = NAN;  // NaN where p does not dip (p_min > 0.95): no threshold to read
};

/// The dips of the rotations in `runs` by at most 90 degrees (those a fit may see); the
/// held-out turns and every other protocol are left out.
std::vector<TurnDip> fitted_turn_dips(const std::vector<StructureRun>& runs);

struct StructureStudy {
  StructureFitSettings settings;
  StructureFitResult fit;
  std::vector<std::string> objective;  // labels of the (averaged) runs in the fit
  std::vector<ReversalComparison> comparisons;
  std::string material_prm;  // subsection Material of the fitted structured_zr law
  std::vector<std::string> notes;
  bool in_sample = false;  // the reversals were fitted (diagnostic)
  std::string identifiability;  // Markdown table (calibration/identifiability.h)
  std::vector<std::string> fixed;  // keys no data determined, fixed at their start values
  std::vector<TurnDip> turn_dips;  // of the fitted turns (fitted_turn_dips of the objective)
};

/// True for the runs every structure fit holds out: reversals, and rotations of the shear
/// direction by more than 90 degrees.
bool held_out_protocol(const StructureRun& run);

/// The study on the runs of a calibration; parameters_json is the calibration's
/// parameters.json (the coefficient law of both laws).
StructureStudy run_structure_study(const CalibrationResult& calibration, const std::vector<DemRun>& runs,
                                   const std::string& parameters_json, const StructureStudySettings& settings);

/// DIR/structure.prm (the fitted law), DIR/structure_comparison.csv (one block per
/// reversal), DIR/structure.md and DIR/plots/structure_reversal*.png.
void write_structure_study(const StructureStudy& study, const std::string& dir, bool plots);

/// The Markdown table of a comparison (one row per series).
std::string comparison_table(const ReversalComparison& c);

}  // namespace grainflow::calibration

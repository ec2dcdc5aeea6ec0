// Calibration of the structured_zr law (constitutive/structure/structured_zr.h): its
// structure parameters are fitted by bounded least squares to DEM series of stress,
// coordination number Z and fabric deviator together, on start-up (from an unjammed
// packing), steady shear and cessation, with the coefficient law (c1..c4, tau_p, tau_f)
// held at its ZR calibration. Because Z and the fabric are in the objective, zeta = Z/Z_ss
// and the fabric deviator a are calibrated against what the DEM measures, not free knobs.
#pragma once

#include <string>
#include <vector>

#include "calibration/dem_run.h"
#include "calibration/global_search.h"
#include "calibration/least_squares.h"
#include "calibration/model_series.h"
#include "constitutive/model.h"

namespace grainflow::calibration {

/// How the law's network density maps to the DEM's coordination number:
/// Z = Z_offset + zeta (Z_ss - Z_offset). Z_offset is the coordination number of a packing
/// that carries no stress (the contacts of a flowing, unjammed packing: collisions and
/// rattlers); 0 makes zeta = Z / Z_ss.
struct NetworkScale {
  double Z_ss = 6.0;
  double Z_offset = 0.0;
  double Z(double zeta) const { return Z_offset + zeta * (Z_ss - Z_offset); }
  double zeta(double Z) const { return (Z - Z_offset) / (Z_ss - Z_offset); }
};

/// One run in the objective: what the DEM measured at times t (fabric, Z may be empty).
struct StructureRun {
  std::string label;
  ProtocolSpec protocol;  // steady = start-up from rest at t0, reversal, cessation
  double phi = 0.6;
  std::vector<double> t;
  std::size_t switch_index = 0;  // first sample after the switch (t.size() if none)
  std::vector<Vec6> stress;      // Cauchy stress, tension positive (Voigt)
  std::vector<double> Z;         // coordination number
  std::vector<Vec6> fabric;      // fabric deviator A - tr(A)/3 I (Voigt)
  std::string preparation = "lattice";  // the DEM packing the run started from
  /// DemRun::replica_key(): runs with the same non-empty key are averaged as replicas.
  std::string replica;
  /// Start the law from the first sample (stress, Z, fabric) instead of its rest state: a
  /// prepared jammed packing starts under pressure with a network.
  bool measured_start = false;
  /// The measured start lies inside a start-up (after start_after_gap_closing): the DEM's
  /// stress there holds the law's viscous part too, which is taken off before the rest is
  /// given to the structural stress.
  bool sheared_start = false;
  /// Start the law in its steady state at the first rate (a run with initial_state steady, a
  /// restart branch): the measured stress then holds the viscous part too, which a measured
  /// start would count again as structure. Takes precedence over measured_start.
  bool steady_start = false;
  /// The steady coordination number of the run's state, measured (NaN: the fit's Z_ss). With
  /// runs at several states each maps zeta to Z with its own state's value.
  double Z_ss = NAN;
  /// The run's own noise levels (NaN: the fit's), e.g. those of its state.
  double stress_noise = NAN, Z_noise = NAN, fabric_noise = NAN;
  /// First sample with residuals in the fit: the law is integrated from t0, the samples
  /// before this one are another run's too (count_shared_samples_once) and count there.
  std::size_t fitted_from = 0;
};

/// Branches of one parent hold the parent's samples up to their switch, byte for byte (the
/// DEM's branches, docs/dem.md; also their ensemble means over the same seeds). Counted in
/// every branch, the parent's start-up and steady shear would weigh as many times as there
/// are branches, and the fit's covariance would count them as that many measurements. Sets
/// each run's fitted_from past the leading samples (times, stress, Z, fabric all equal) it
/// shares with an earlier run of the list: every sample counts once, in the first run that
/// holds it.
void count_shared_samples_once(std::vector<StructureRun>& runs);

/// The model along a run's protocol at the run's times: stress, zeta and fabric (zeta = 1,
/// fabric 0 for a model without them, e.g. the ZR law). Samples before switch_index are
/// left limits at the switch, samples from switch_index on are after the jump.
struct StructureSeries {
  std::vector<Vec6> stress;
  std::vector<double> zeta;
  std::vector<Vec6> fabric;
};

/// How the point driver integrates the model inside the fit (deterministic fixed steps by
/// default, so that the finite-difference Jacobian of the fit is smooth).
struct StructureIntegration {
  std::string method = "implicit";
  double time_step = 0.02;
  double tolerance = 1e-9;
  /// Start-up from the streaming state (grains moving with the shear profile, as the DEM
  /// starts: sigma_p = 0, no jump at t = 0) or from rest (the jump rule with c4 at rest,
  /// which with a dense law c4 ~ 1/max(g, gamma_min) is a spike of c4(gamma_min) D).
  bool streaming_start = true;
};

/// `scale` maps the measured Z(0) to zeta(0) for a measured start. A measured start outside
/// the law's domain (StructuredZR::check_admissible) is an InputError naming the run; a state
/// that leaves it later (integration error) a NumericalError naming the run and the time.
StructureSeries structure_series(const constitutive::Model& model, const StructureRun& run,
                                 const StructureIntegration& integration = {}, const NetworkScale& scale = {});


/// Names of the parameters the fit can free: the structured_zr keys (fabric_rate,
/// fabric_amplitude, network_build, network_break, network_exponent, network_rest,
/// network_viscous, network_cooperative, network_alignment) and Z_ss, Z_offset.
const std::vector<std::string>& structure_fit_parameter_names();

/// The least-squares options of the structure fit (see StructureFitSettings::options).
inline LeastSquaresOptions structure_least_squares_options() {
  LeastSquaresOptions o;
  o.jacobian_step = 1e-4;
  o.restarts = 3;
  return o;
}

struct StructureFitSettings {
  /// Subsection Material with the coefficient law and starting values of the structure keys
  /// (Model is forced to structured_zr).
  ParameterValues material{"Material"};
  NetworkScale network;               // starting values (Z_ss, Z_offset free or fixed)
  std::vector<std::string> free = {"fabric_rate", "fabric_amplitude", "network_build", "network_break", "Z_ss"};
  /// Noise levels (one standard deviation) of each measured quantity: residuals are divided
  /// by them, so the covariance of the fit is in the units of the parameters.
  double stress_noise = 1.0;
  double Z_noise = 1.0;
  double fabric_noise = 1.0;
  StructureIntegration integration;
  /// The residuals come from an adaptive integration (tolerance 1e-9): a Jacobian step of
  /// ~sqrt(1e-9), and restarts from where the damped iteration stalls. Measured on the
  /// two-state DEM study (examples/structure/README.md): with the default 1e-6 step and no
  /// restart, 25 polished starts ended at 25 different residual sums (those traced stopped
  /// after 6-29 iterations with "no further decrease"), most of them not minima.
  LeastSquaresOptions options = structure_least_squares_options();
  /// local: starts of the least-squares search: the given values, then all free values
  /// halved, then doubled (clamped to the bounds); the smallest residual sum wins.
  /// global: calibration/global_search over the bounds of every free key, then the LM
  /// polish (the objective of a few averaged series has several minima of similar depth).
  /// none: no fit; the law of `material` is scored on the runs (the per-run RMS and the
  /// residual sum of the same objective): a law calibrated before, judged on other data.
  /// With free keys, their Jacobian and covariance at the keys given, with no step (the
  /// fit's own, at the keys a fit ended at on its runs); a key outside the box is an error,
  /// not moved into it.
  std::string search = "local";
  int starts = 1;
  GlobalSearchOptions global;
};

/// Bounds of a fit parameter and its typical size (InputError naming the known ones for an
/// unknown name).
struct StructureBounds {
  double lower, upper, typical;
};
StructureBounds structure_fit_bounds(const std::string& name);

struct StructureFitResult {
  std::vector<std::string> names;  // = settings.free
  Eigen::VectorXd value, sigma;    // estimates and one-sigma uncertainties
  ParameterValues material{"Material"};  // the fitted Material section (Model = structured_zr)
  NetworkScale network;
  LeastSquaresResult least_squares;
  /// Per run: RMS of the weighted residuals of stress, Z and fabric (about 1 when the model
  /// fits to the stated noise).
  std::vector<double> stress_rms, Z_rms, fabric_rms;
  /// Rows of least_squares.jacobian (weighted residuals) that belong to each run.
  std::vector<std::vector<int>> run_rows;
  std::string search_method;    // local, or the global method that ran (nlopt, halton)
  int global_evaluations = 0;   // objective evaluations of the global phase
  std::vector<double> local_rss;  // global: the weighted RSS of each start after its short polish
  /// The residuals' statistical inefficiency g at the fit (calibration/residual_correlation.h):
  /// least_squares.covariance counts every sample as independent, g times it does not.
  double inefficiency = 1;
};

/// The structured_zr model of `material` (Model forced to structured_zr).
std::unique_ptr<constitutive::Model> structured_model(const ParameterValues& material);

StructureFitResult fit_structure(const std::vector<StructureRun>& runs, const StructureFitSettings& settings);

/// The levels a run's residuals of stress, Z and fabric are divided by: its own, or the fit's
/// where it has none.
struct NoiseLevels {
  double stress = NAN, Z = NAN, fabric = NAN;
};
NoiseLevels noise_levels_of(const StructureRun& run, const StructureFitSettings& settings);
std::vector<NoiseLevels> noise_levels(const std::vector<StructureRun>& runs, const StructureFitSettings& settings);

/// Maximum likelihood with a variance of its own per run and quantity (stress, Z, fabric):
/// each run's levels become the RMS of its residuals of that quantity at `fit` (the fit of
/// these runs with these settings: the weighted RMS times the level used), but never below
/// `floor` (the DEM's noise levels, noise_levels() before any scaling: the ML alone would give
/// a frozen Z after a cessation, fitted to 0.09 of its noise, eleven times its weight). Where
/// the law's misfit and not the DEM's noise sets the residuals, the noise levels let the run
/// with the largest misfit over the smallest noise steer the fit; fitted again on the scaled
/// levels, and repeated, the fit converges to the estimates of the model with a variance per
/// run and quantity (docs/structure.md, "Reweighting").
void scale_noise_by_misfit(std::vector<StructureRun>& runs, const std::vector<NoiseLevels>& floor,
                           const StructureFitSettings& settings, const StructureFitResult& fit);

/// The network scale of a run: the fit's, with the run's own Z_ss where given.
NetworkScale network_scale_of(const StructureRun& run, const NetworkScale& fit);

/// A DEM run as a StructureRun: stress (contact or total) from stress.csv, Z, and the fabric
/// deviator from the columns Axx, Ayy, Azz, Axy (Axz, Ayz when present, else 0) if written.
StructureRun structure_run_of(const DemRun& run, StressPart part);

/// A start-up from a packing prepared below jamming (lattice, unjammed) first closes the gaps
/// its preparation left: at phi = 0.6 Z rises from 0.04 to 3.4 (2/3 of its steady value)
/// within a strain of 0.01, then over a strain of ~2 to the steady value. The law's one
/// creation rate is that of a sheared network (what rebuilds it after a turn); fitted on the
/// gap closing too it follows that instead (docs/structure.md, "Gap closing"). Drops the
/// samples before the strain `gap_strain` from the start (a sample within 1e-6 of gap_strain,
/// relative, counts as reached: output times carry round-off) and marks the run to start
/// there in the measured state (sheared_start). Runs from a jammed packing, restart branches and runs without a
/// start-up (steady_start) are left as they are; gap_strain = 0 changes nothing. Throws
/// InputError when no sample before the run's switch is left.
void start_after_gap_closing(StructureRun& run, double gap_strain);

}  // namespace grainflow::calibration

// The calibration pipeline (docs/calibration.md): DEM runs grouped by
// state (phi, gamma_dot) -> steady averages, tau_p (age tail), tau_f, c1..c4 (steady
// inversion and/or transient fit) -> laws over gamma_eq -> validation on the held-out
// reversal runs -> parameters.json, validation.csv, report.md, plots.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calibration/dem_run.h"
#include "calibration/parameters_file.h"
#include "calibration/rate_laws.h"
#include "calibration/steady_inversion.h"
#include "calibration/steady_window.h"
#include "calibration/tail_fit.h"
#include "calibration/tau_f.h"
#include "calibration/transient_fit.h"
#include "calibration/validation.h"
#include "common/parameters.h"

namespace grainflow::calibration {

struct FitSettings {
  std::string mode = "both";  // steady | transient | both
  StressPart part = StressPart::contact;
  std::string stress_name = "contact";
  SteadySettings steady;
  TailFitSettings tail;
  TransientSettings transient;
  std::string power_laws = "auto";  // auto | true | false
  double rest_rate = 0;             // gamma_min of the table law; 0: slowest calibrated rate
  double cessation_skip = -1;       // time after a cessation ignored by the decay fit
  double fixed_tau_p = 0;           // > 0: tau_p of every state (no age histograms needed)
};

/// subsection Fit; subsection Sweep (declared here, read by the command).
SectionSpec fit_section();
SectionSpec sweep_section();
FitSettings fit_settings(const ParameterValues& fit, const ParameterValues& sweep);

/// Everything learnt at one state.
struct StatePoint {
  double phi = NAN, gamma_dot = NAN;
  std::vector<const DemRun*> steady_runs, cessation_runs, reversal_runs;
  std::vector<const DemRun*> other_runs;  // rate_step, rotation: held out, validated
  std::vector<SteadyAverage> windows;  // one per run used for the steady average
  SteadyAverage steady;                // pooled over runs
  Vec6 noise_std = Vec6::Zero();
  double inefficiency = 1;
  std::optional<TailFit> tail, tail_ended;
  TauFResult tau_f;
  SteadyInversion inversion;
  CalibrationPoint steady_point;
  std::optional<TransientFit> transient;
  std::vector<std::string> notes;
};

struct CalibrationResult {
  FitSettings settings;
  std::vector<StatePoint> states;
  ParametersFile steady_parameters, transient_parameters;
  bool have_steady = false, have_transient = false;
  std::vector<Validation> validations;
  std::vector<RateIndex> rate_indices;
  std::vector<std::string> notes;
  /// The file written as parameters.json (steady for steady/both, transient for transient).
  const ParametersFile& primary() const { return have_steady ? steady_parameters : transient_parameters; }
};

/// Reads every run directory (ages needed unless Fixed tau_p is set).
std::vector<DemRun> read_runs(const std::vector<std::string>& dirs, const FitSettings& settings);

CalibrationResult calibrate_runs(const std::vector<DemRun>& runs, const FitSettings& settings);

/// What the Couette flows will refuse in a calibrated point (a negative c4, the
/// instantaneous viscosity: fem::CouetteSolver::check_well_posed), as notes for the report;
/// `mode` names the fit (steady, transient). Empty when nothing is.
std::vector<std::string> flow_admissibility_notes(const CalibrationPoint& p, const std::string& mode);

/// Writes DIR/parameters.json (and parameters_transient.json in mode both),
/// DIR/validation.csv, DIR/report.md and the PNG plots.
void write_calibration(const CalibrationResult& result, const std::string& dir,
                       const std::map<std::string, std::string>& provenance, bool plots);

}  // namespace grainflow::calibration

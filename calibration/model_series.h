// The constitutive model run along the protocol of a DEM run, sampled at the DEM times:
// what the transient fit and the validation compare with the DEM series.
#pragma once

#include <memory>
#include <vector>

#include "calibration/dem_run.h"
#include "calibration/parameters_file.h"
#include "common/shear_history.h"
#include "constitutive/model.h"

namespace grainflow::calibration {

/// The protocol of a DEM run as the point driver sees it: starts from rest at t = t0 of the
/// run (the DEM start-up is a start from rest too), or, for a run that says initial_state =
/// steady (a restart branch), in the law's steady state at the first rate, whose stress
/// already holds the viscous part (no jump at t0). Kinds and their meaning are those of
/// common/shear_history.h.
struct ProtocolSpec {
  std::string kind = "steady";  // steady | reversal | cessation | rate_step | rotation
  double shear_rate = 1;
  double switch_time = INFINITY;
  double t0 = 0;        // first DEM time (the model starts from rest there)
  double end_time = 1;  // last DEM time
  double rotation_angle = 180;  // rotation [degrees]
  double rate_factor = 1;       // rate_step
  bool steady_start = false;    // start in the steady state at shear_rate (not from rest)
};
ProtocolSpec protocol_of(const DemRun& run);
/// A run that starts sheared and switches at or before its first sample (a branch without
/// steady rows) starts an instant before the switch.
void start_before_switch(ProtocolSpec& p);
/// The shear history the point driver runs for `p`: times from t0, a run without a switch
/// (steady, or a switch at infinity) shears at the constant rate to the end.
ShearHistory point_history(const ProtocolSpec& p);

/// The Zhang-Rauenzahn model with the `table` law built from `file` in memory.
std::unique_ptr<constitutive::Model> table_model(const ParametersFile& file, bool extrapolate);
/// A one-point table: coefficients of `point`, rest rule gamma_min (Extrapolate on, so a
/// gamma_min below the point's rate uses the single-rate dense scaling of the table law).
std::unique_ptr<constitutive::Model> point_model(const CalibrationPoint& point, double gamma_min);

/// Model stress (Voigt) at the DEM times t; samples with index >= switch_index are taken
/// after the jump at the switch.
std::vector<Vec6> model_series(const constitutive::Model& model, const ProtocolSpec& protocol, double phi,
                               const std::vector<double>& t, std::size_t switch_index);

}  // namespace grainflow::calibration

// tau_f, the force relaxation time of contacts (docs/calibration.md, Extraction).
//
// serial (Maxwell spring-dashpot) contacts: tau_f = R/K from the contact parameters in
// summary.json, exact; checked against the decay of sigma_xy after a cessation when such a
// run exists (the decay time there is 1/(1/tau_p,rest + 1/tau_f) in the model).
// parallel (dry) contacts: the decay of sigma_xy after cessation, s(t) = s_inf +
// A exp(-(t - t_s)/T) fitted beyond the fast drop (tau_f = T, assuming tau_p is infinite at
// rest, seed 001); where the stress does not decay within the run, a lower bound
// T > 1 / (k + 2 sigma_k) from the relative slope k of a straight-line fit (95 %). The
// model then uses tau_f = inf (no force relaxation) and the bound is reported.
#pragma once

#include <string>

#include "calibration/dem_run.h"
#include "calibration/parameters_file.h"

namespace grainflow::calibration {

/// R/K from the contact parameters (keys R and K; or R_n, K_n; or damping and stiffness).
/// Throws InputError naming `where` if they are absent.
double serial_tau_f(const RunSummary& summary, const std::string& where);

struct DecayFit {
  bool decays = false;        // an exponential decay was resolved
  bool relaxed_in_drop = false;  // |sigma_xy| after the fast drop < 10 % of the steady value
  double T = NAN, sigma_T = NAN;
  double lower_bound = NAN;   // when !decays: T > lower_bound (95 %)
  double s_switch = NAN;      // sigma_xy just before the switch (mean of the last samples)
  double s_after = NAN;       // first sample after the fast drop
  double s_end = NAN;         // mean over the last 10 % of the run
  double window = NAN;        // observed time after the switch
};

/// Decay of sigma_xy after the cessation at run.protocol.switch_time, ignoring the first
/// `skip` time units after it (default: two samples) where the fast drop happens.
DecayFit fit_cessation_decay(const DemRun& run, StressPart part, double skip = -1);

struct TauFResult {
  Estimate estimate;            // what was measured (exact, estimate or lower_bound)
  double model_value = INFINITY;  // what the model uses
  std::string note;
  DecayFit decay;               // from a cessation run, if any
  bool have_decay = false;
};

/// tau_f for one state from the contact law and the cessation runs there (may be empty).
TauFResult extract_tau_f(const RunSummary& summary, const std::vector<const DemRun*>& cessations, StressPart part,
                         const std::string& where, double skip = -1);

}  // namespace grainflow::calibration

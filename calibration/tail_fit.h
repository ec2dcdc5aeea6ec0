// tau_p from the exponential tail of a contact-age histogram (docs/calibration.md, Extraction):
// beyond a head of about one binary-collision time, P(age) ~ exp(-age / tau_p).
//
// For a tail starting at bin k the expected count of bin i >= k is
//   mu_i = A (exp(-(lo_i - lo_k)/tau) - exp(-(hi_i - lo_k)/tau)),
// fitted by Poisson maximum likelihood (each bin weighted by its own count, zero counts
// included). A is profiled out (A = N_tail / sum f_i), so the fit is a 1-D maximisation in
// ln tau. The confidence interval is the profile-likelihood interval (drop of z^2/2);
// sigma is the curvature of the profile at the optimum. Both are widened by
// sqrt(max(1, D/dof)) (quasi-Poisson) when the deviance D shows over-dispersion, e.g.
// from counting the same contact in successive snapshots.
//
// Tail start: the first bin from which the fit is acceptable: D/dof below the dispersion of
// the far tail (median D/dof over the later half of the admissible starts) times
// 1 + 3 sqrt(2/dof), and tau within two combined sigmas of the fit started where half of
// the tail counts remain (stability). A head that decays faster or slower than the tail
// fails these tests until its bins are dropped.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace grainflow::calibration {

struct TailFitSettings {
  double tail_start = -1;    // < 0: automatic; otherwise the age where the tail starts
  double min_counts = 100;   // counts the tail must hold
  int min_bins = 4;          // non-empty bins the tail must hold
  double z = 1.959964;       // confidence interval half-width in sigmas (95 %)
};

struct TailFit {
  double tau = NAN, sigma = NAN;  // estimate and one-sigma uncertainty
  double ci_lo = NAN, ci_hi = NAN;
  double tail_start = NAN;         // lower edge of the first tail bin
  std::size_t first_bin = 0;
  double amplitude = NAN;          // A (counts)
  double counts = 0;               // counts in the tail
  double deviance = NAN;
  int dof = 0;
  double dispersion = 1;           // max(1, D/dof) applied to sigma and the interval
  std::vector<double> tau_by_start;  // the fit from every admissible start (diagnostics)
  std::vector<double> start_ages;
};

/// Fits the tail; throws InputError naming `where` when no admissible tail exists.
TailFit fit_exponential_tail(const std::vector<double>& lo, const std::vector<double>& hi,
                             const std::vector<double>& counts, const TailFitSettings& settings,
                             const std::string& where);

}  // namespace grainflow::calibration

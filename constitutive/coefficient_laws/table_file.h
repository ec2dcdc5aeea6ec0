// parameters.json: the data of the `table` coefficient law (table.h), as `grainflow calibrate`
// writes it and the law reads it. Versioned schema ("schema": "grainflow.parameters",
// "version": 1), described in docs/calibration.md. The schema lives with the law that reads
// it; calibration/ fills these structs and writes them.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace grainflow::constitutive {

inline constexpr const char* kParametersSchema = "grainflow.parameters";
inline constexpr int kParametersVersion = 1;

/// A calibrated number with its one-sigma uncertainty. `kind` says what it is:
/// "estimate" (value +- sigma), "lower_bound" (value is a bound, sigma unused),
/// "exact" (from the contact law, sigma 0), "fixed" (imposed by the user).
struct Estimate {
  double value = NAN;
  double sigma = NAN;
  std::string kind = "estimate";
};

/// Everything calibrated at one state (phi, gamma_dot).
struct CalibrationPoint {
  double phi = NAN;
  double gamma_dot = NAN;
  Estimate tau_p, tau_f;
  Estimate c[4];                 // c1..c4
  Estimate tau_p_ended;          // tail of ended-contact lifetimes (a check on tau_p)
  std::string tau_f_model_note;  // how the tau_f the model uses was chosen
  /// The tau_f the model uses (inf when only a lower bound is known: no force relaxation).
  double tau_f_model = INFINITY;
  int runs = 0;                  // independent runs (seeds) behind this point
  std::vector<std::string> sources;
};

/// q(gamma) = prefactor * gamma^exponent fitted over [gamma_lo, gamma_hi] at one phi, with
/// the covariance of (ln prefactor, exponent). For sign-changing quantities sign = -1 means
/// q = -prefactor * gamma^exponent. rate_index: seed-004 index of a stress component,
/// sigma ~ gamma^(2 c), so c = exponent / 2.
struct PowerLaw {
  std::string quantity;  // tau_p, kappa, c1..c4, sxy, syy, pressure
  double phi = NAN;
  double prefactor = NAN, exponent = NAN;
  double sigma_ln_prefactor = NAN, sigma_exponent = NAN, cov_ln_prefactor_exponent = NAN;
  double sign = 1.0;
  double gamma_lo = NAN, gamma_hi = NAN;
  double chi2_per_dof = NAN;
  int points = 0;
  double evaluate(double g) const { return sign * prefactor * std::pow(g, exponent); }
};

/// How well a table interpolates between its own nodes (written by `grainflow map`, docs/map.md,
/// "Interpolation error"): the steady stress of the table without one node (kind "rate": the
/// node left out of its phi row) or without its whole phi row (kind "phi") at that node's
/// state, against the node's own DEM stress. The law does not read it.
struct InterpolationCheck {
  std::string kind;
  double phi = NAN, gamma_dot = NAN;
  double z_sxy = NAN, z_p = NAN;      // (table - DEM) / sqrt(se_DEM^2 + se_table^2)
  double rel_sxy = NAN, rel_p = NAN;  // (table - DEM) / DEM
};

struct ParametersFile {
  int version = kParametersVersion;
  std::string fit_mode = "steady";  // steady | transient | both (what the c_i of `points` are)
  std::string stress = "contact";   // contact | total
  /// Rest rule of the table law: coefficients at gamma_eq < gamma_min are those at gamma_min.
  double gamma_min = NAN;
  std::vector<CalibrationPoint> points;
  std::vector<PowerLaw> laws;
  std::map<std::string, std::string> provenance;  // free text: command, date, DEM scene...
  std::vector<InterpolationCheck> interpolation_checks;  // optional
};

/// Writes `p` as JSON (atomically). Infinite numbers are written as the string "inf".
void write_parameters_file(const std::string& path, const ParametersFile& p);
std::string parameters_to_json(const ParametersFile& p);

/// Reads and validates a parameters.json; throws InputError naming the file and the
/// offending key (wrong schema or version, missing or non-numeric values, no points).
ParametersFile read_parameters_file(const std::string& path);
ParametersFile parameters_from_json(const std::string& text, const std::string& where);

}  // namespace grainflow::constitutive

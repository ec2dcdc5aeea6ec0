// Calibration of the `mu_i` law (constitutive/mu_i.h, docs/model.md "mu(I) law") from steady
// DEM runs (docs/calibration.md, "mu(I) from a steady sweep").
//
// Each steady run gives one point: the inertial number I = |gamma_dot| d sqrt(rho_s / p), the
// effective friction mu_e = sigma_xy sign(gamma_dot) / p and the run's volume fraction, with
// standard errors from the block covariance of the steady window (calibration/steady_window.h,
// delta method). Two weighted least-squares fits (calibration/least_squares.h):
//   friction    mu_e = mu_s + (mu_2 - mu_s) / (1 + I_0 / I)   over the points (I exact)
//   dilatancy   I    = (phi_max - phi) / b                      over the points (phi exact: the
//               runs are volume controlled, so I carries the noise)
// The covariance is (J^T W J)^-1 with the points' own standard errors, scaled by
// max(1, chi2/dof) where there are more points than free parameters (as calibration/rate_laws.h).
// The data determine at most as many parameters as they have distinct values: with n distinct
// I the friction fit frees mu_s (n = 1), mu_s and mu_2 - mu_s (n = 2), all three (n >= 3), the
// others held at the `assumed` values (kind "assumed"); with one phi the dilatancy fit frees
// phi_max only (b assumed): a single phi fixes one point (phi, I*) of the line, which is all a
// flow at that phi uses.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/dem_run.h"
#include "calibration/parameters_file.h"
#include "calibration/steady_window.h"
#include "constitutive/mu_i.h"

namespace grainflow::calibration {

/// One steady state of a run.
struct MuIPoint {
  double phi = NAN, gamma_dot = NAN;
  double I = NAN, sigma_I = NAN;
  double mu = NAN, sigma_mu = NAN;
  double pressure = NAN, sigma_pressure = NAN;
  double grain_diameter = NAN, grain_density = NAN;
  std::string source;
};

/// The steady point of `run` (its steady window before any switch). The grain diameter (twice
/// the mean radius) and density come from the run's summary.json ("particles"): InputError
/// naming the file where they are missing.
MuIPoint mu_i_point(const DemRun& run, StressPart part, const SteadySettings& settings);

struct MuIFriction {
  Estimate mu_s, mu_2, I_0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (mu_s, mu_2, I_0); zero where held
  /// (mu_2 - mu_s) / I_0, the slope dmu/dI at I = 0: what points at I << I_0 determine.
  Estimate initial_slope;
  double chi2 = NAN;
  int points = 0, free = 0, dof = 0;
};

struct MuIDilatancy {
  Estimate phi_max, b;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of (phi_max, b); zero where held
  double chi2 = NAN;
  int points = 0, free = 0, dof = 0;
};

struct MuIFit {
  MuIFriction friction;
  MuIDilatancy dilatancy;
  double grain_diameter = NAN, grain_density = NAN;
  std::vector<MuIPoint> points;
  /// What the data do not determine, and fits whose scatter exceeds the stated errors.
  std::vector<std::string> notes;
  /// The law's parameters: the estimates (assumed values where held).
  constitutive::MuIParameters parameters() const;
};

/// Friction fit over (I, mu_e, sigma_mu); `assumed` supplies mu_2 - mu_s and I_0 where held.
/// InputError without points or with a non-positive I or standard error.
MuIFriction fit_mu_i_friction(const std::vector<MuIPoint>& points, const constitutive::MuIParameters& assumed,
                              std::vector<std::string>& notes);
/// Dilatancy fit over (phi, I, sigma_I); `assumed` supplies b where held.
MuIDilatancy fit_mu_i_dilatancy(const std::vector<MuIPoint>& points, const constitutive::MuIParameters& assumed,
                                std::vector<std::string>& notes);
/// Both fits; the points must share the grain (diameter and density to 1e-9).
MuIFit fit_mu_i(const std::vector<MuIPoint>& points, const constitutive::MuIParameters& assumed);

/// The calibrated keys with their uncertainties, the points and the notes
/// ("schema": "grainflow.mu_i", "version": 1; docs/calibration.md).
nlohmann::json mu_i_json(const MuIFit& fit);

}  // namespace grainflow::calibration

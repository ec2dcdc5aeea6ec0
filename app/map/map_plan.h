// The regime map of docs/map.md: a grid of solid fraction C x dimensionless stiffness
// K* = K_n / (rho D^3 gamma_dot^2) run as steady simple shear of the embedded DEM. K* is set
// through the shear rate at the DEM scene's fixed K_n (the inverse of the DEM's own K*, see
// shear_rate_for), so every grid point is one run of the calibration sweep
// (app/calibrate/sweep.h) and K* is exact up to rounding.
#pragma once

#include <string>
#include <vector>

#include "app/calibrate/sweep.h"
#include "common/parameters.h"

namespace grainflow::map {

struct MapPlan {
  std::vector<double> volume_fractions;  // C
  std::vector<double> stiffness_numbers;  // K*
  double friction = 0.5, restitution = 0.7, polydispersity = 0.1;
  long particles = 256;
  double strain = 5;         // total strain of every run; the steady window is its second half
  double sample_strain = 0.02;  // strain between stress.csv rows
  int seeds = 1, jobs = 1;
};

/// subsection Map: the grid, the material and the run length.
SectionSpec map_section();

/// Reads subsection Map; throws InputError naming `Map/<key>` for an empty or unsorted grid,
/// a repeated value or a volume fraction outside (0, 0.74).
MapPlan map_plan(const ParameterValues& map);

#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
/// gamma_dot = sqrt(K_n / (rho D^3 K*)) with the DEM's rho and D (dem/measure/dimensionless.h:
/// rho = m / (4/3 pi a^3), D = 2 a), so that the run's summary reports K_star = K*.
double shear_rate_for(const dem::SceneConfig& scene, double stiffness_number);

/// `base` with the plan's material, particles and statistics (stress, pressure, groups, ages).
dem::SceneConfig map_scene(const dem::SceneConfig& base, const MapPlan& plan);

/// One K* row of the grid as a calibration sweep: the scene at gamma_dot = shear_rate_for(K*),
/// sampled every `sample_strain`, and the sweep over every C of steady runs of `strain`
/// (End time = strain / gamma_dot).
struct MapRow {
  dem::SceneConfig scene;
  calibration::SweepPlan sweep;
};
MapRow map_row(const dem::SceneConfig& scene, const MapPlan& plan, double stiffness_number);

/// Every grid point run (finished points are kept: run_sweep reuses a run whose run.key
/// matches); the run directories, K* row by K* row, C within a row.
std::vector<std::string> run_map(const dem::SceneConfig& base, const MapPlan& plan, const std::string& dir,
                                 bool progress);
#endif

}  // namespace grainflow::map

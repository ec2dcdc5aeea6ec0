// The table of the regime map (docs/map.md): one row per grid point (C, K*) with the steady
// state of its DEM run(s) in the seed-004 variables, and the rate index computed from the
// rows of one C.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace grainflow::map {

/// A measured value and its standard error (block averages of one run, or the spread of
/// the seeds' values over sqrt(seeds) when there are several).
struct Measured {
  double value = NAN, se = NAN;
};

struct MapPoint {
  double C = NAN, K_star = NAN, gamma_dot = NAN;
  int seeds = 0;
  Measured Z;          // coordination number 2 contacts / N
  Measured tau_star;   // |tau_xy| / (rho D^2 gamma_dot^2), total stress
  Measured p_star;     // p / (rho D^2 gamma_dot^2)
  Measured mu_e;       // tau / p
  Measured m_prime;    // mean contact lifetime / binary contact time - 1
  Measured group_max;  // largest contact group / N
  Measured tau_p_gamma_dot;  // tail time of the live contact ages times gamma_dot
  Measured rate_index;       // c = 1 - d ln tau* / d ln K* (rate_indices)
  // The steady total (contact + kinetic) stress itself, tension positive, in the DEM's units:
  // what the coefficient table of the map (map_coefficients.h) is inverted from.
  Measured sigma_xx, sigma_yy, sigma_zz, sigma_xy;
};

/// The steady state of one run directory (summary.json, ages.csv) in the map's variables.
MapPoint read_map_point(const std::string& run_dir);

/// The grid point of several seeds' runs of the same (C, K*).
MapPoint combine_seeds(const std::vector<MapPoint>& seeds);

/// The rate index c = 1 - b of tau* = a K*^b (docs/map.md): b the local slope of ln tau*
/// against ln K* at fixed C, by central differences inside a C row and one-sided at its ends;
/// NAN where a row has a single K*. Fills every point's rate_index; points of one C need not
/// be adjacent, but must have distinct K*.
void rate_indices(std::vector<MapPoint>& points);

/// Writes the table as CSV (columns in docs/map.md).
void write_map_table(const std::vector<MapPoint>& points, const std::string& path);

/// Reads a map.csv written by write_map_table; throws InputError naming the file and a
/// missing column.
std::vector<MapPoint> read_map_table(const std::string& path);

}  // namespace grainflow::map

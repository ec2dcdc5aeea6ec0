// The interpolation error of the map's coefficient table (docs/map.md, "Interpolation
// error"): the steady stress the `table` law gives at a state, with the standard error it
// inherits from the grid points, against a DEM state not in the table: a held-out run, or a
// grid point of its own left out (leave-one-out), which says where the grid is too coarse.
#pragma once

#include <string>
#include <vector>

#include "app/map/map_table.h"
#include "constitutive/coefficient_laws/table_file.h"

namespace grainflow::map {

/// The table's steady sigma_xy and p = -tr sigma / 3 at one state, against the DEM's.
struct TableComparison {
  std::string kind;  // "rate", "phi" (leave-one-out) or "held-out"
  double C = NAN, K_star = NAN, gamma_dot = NAN;
  Measured dem_sxy, table_sxy, dem_p, table_p;
  double z_sxy() const;  // (table - DEM) / sqrt(se_DEM^2 + se_table^2)
  double z_p() const;
};

/// The steady stress of the table of `grid` (map_coefficients.h) at `state`'s C and gamma_dot
/// against `state`'s DEM stress. The table's standard error is propagated linearly: each
/// stress component of each grid point moved by its standard error, one at a time (the
/// components and points taken as independent, as the map keeps only standard errors).
/// Throws InputError (the law's) where the state is outside the table.
TableComparison compare_with_table(const std::vector<MapPoint>& grid, const MapPoint& state, const std::string& kind);

/// Leave-one-out at every interior grid point (docs/map.md): kind "rate", the point left out
/// of its C row, for the rows' interior rates; kind "phi", the point's whole C row left out,
/// for the interior rows. Needs a full grid (every C at every K*).
std::vector<TableComparison> leave_one_out(const std::vector<MapPoint>& grid);

/// The comparisons as DIR/table_check.csv (columns in docs/map.md).
void write_comparisons(const std::vector<TableComparison>& rows, const std::string& path);

/// The leave-one-out figures as table.json keeps them.
std::vector<constitutive::InterpolationCheck> interpolation_checks(const std::vector<TableComparison>& loo);

/// One line per kind: how many interior points lie beyond 2 standard errors and the largest
/// |z|, with its state.
std::string interpolation_summary(const std::vector<TableComparison>& rows);

}  // namespace grainflow::map

// The PNG plots of the regime map (common/plot.h): contours over (C, log10 K*) of Z, mu_e,
// tau*, the rate index, m' and the largest group, with the seed-004 statements marked
// (docs/map.md), and m' and tau_p gamma_dot against C, one curve per K*.
#pragma once

#include <string>
#include <vector>

#include "app/map/map_table.h"

namespace grainflow::map {

/// Writes DIR/map_grid.dat and the plots into DIR; returns the markdown of the PNGs (and why
/// any are missing).
std::string write_map_plots(const std::vector<MapPoint>& points, const std::string& dir);

}  // namespace grainflow::map

// The coefficient table of the regime map (docs/map.md, "The coefficient table"): at every
// grid point (C, gamma_dot) the Zhang-Rauenzahn coefficients c1..c4 from the point's steady
// total stress by the calibration's steady inversion (calibration/steady_inversion.h), with
// tau_p from the live contact ages and no force relaxation (tau_f = inf: a steady map has no
// cessation runs to measure it). Written as the parameters.json the `table` coefficient law
// reads (constitutive/coefficient_laws/table_file.h), so that the law gives back each grid
// point's steady stress.
#pragma once

#include <string>
#include <vector>

#include "app/map/map_table.h"
#include "constitutive/coefficient_laws/table_file.h"

namespace grainflow::map {

/// The table of `points`; throws InputError naming a grid point without tau_p or with a
/// non-finite steady stress (no table can reproduce it).
constitutive::ParametersFile map_parameters(const std::vector<MapPoint>& points, const std::string& source);

}  // namespace grainflow::map

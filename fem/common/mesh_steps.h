// The cells of the 1D Couette mesh along the gap (no deal.II): geometric grading toward the
// moving wall, and the wall layer of the mesh from the tolerance (fem::mesh_for_tolerance).
#pragma once

#include <vector>

#include "fem/common/couette_settings.h"

namespace grainflow::fem {

/// Cells for [a, b] with ratio `grading` between the largest and the smallest, the smallest at
/// `a` (toward_a) or at b; uniform for grading 1.
std::vector<double> graded_steps(double a, double b, int cells, double grading, bool toward_a);
/// The cells of d from a to b, the smallest toward a or b: graded_steps, or with d's wall layer
/// (Cells = 0, mesh_for_tolerance) that layer at the wall and graded_steps over the rest.
std::vector<double> mesh_steps(double a, double b, const DiscretizationSettings& d, bool toward_a);

}  // namespace grainflow::fem

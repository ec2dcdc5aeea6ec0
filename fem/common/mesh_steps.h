// The cells of the 1D Couette mesh along the gap (no deal.II): geometric grading toward the
// moving wall, and the wall layer of the mesh from the tolerance (fem::mesh_for_tolerance).
#pragma once

#include <vector>

#include "constitutive/model.h"
#include "fem/common/couette_settings.h"

namespace grainflow::fem {

/// Cells for [a, b] with ratio `grading` between the largest and the smallest, the smallest at
/// `a` (toward_a) or at b; uniform for grading 1.
std::vector<double> graded_steps(double a, double b, int cells, double grading, bool toward_a);
/// The cells of d from a to b, the smallest toward a or b: graded_steps, or with d's wall layer
/// (Cells = 0, mesh_for_tolerance) that layer at the wall and graded_steps over the rest.
std::vector<double> mesh_steps(double a, double b, const DiscretizationSettings& d, bool toward_a);

/// Whether `model` needs the moving-wall layer of the mesh from the tolerance and the resolved
/// first step after a jump (docs/flow.md, "The wall layer: which laws need it"): true where the
/// state's memory, d(dy/dt)/dy, is not affine in the velocity gradient, probed at its steady
/// state at `shear_rate` and volume fraction phi (rates -1, 0, 1, 2 times it). A law whose
/// relaxation rate depends on |gamma_dot| (the dense law's 1/tau_p = gamma_eq / kappa, also in
/// structured_zr; the table law's tau_p(gamma_eq)) forgets in strain, not in time, and keeps
/// what an unresolved wall layer did to it in its first instants; one with a constant
/// relaxation time (plus the spin: the constant law, Jeffreys) or no memory (mu(I)) does not.
/// True also where the probe fails.
bool needs_wall_layer(const constitutive::Model& model, double phi, double shear_rate);

}  // namespace grainflow::fem

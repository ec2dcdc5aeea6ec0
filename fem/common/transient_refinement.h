// Where the transient needs smaller cells (Discretization/Transient refinement, docs/flow.md
// "Transient refinement"). No deal.II here.
//
// The rate-dependent laws relax at a rate proportional to |gamma_dot| (the dense law's
// tau_p = kappa / gamma_eq), which has a kink where gamma_dot changes sign: the stress, and
// through the momentum balance the velocity, are only as smooth as that kink, and on a fixed
// mesh the wall stress converges like h^1.3-1.5 instead of h^(p+1). The kinks are where the
// shear reverses: behind a cessation or a reversal in the elastic recoil, moving through the
// gap. Cells within their own size of a kink are refined until they are no larger than
// kink_cell_size, which shrinks with the tolerance and with the kink's strength |d gamma_dot
// / dy| |s_p| there (a kink where gamma_dot barely crosses zero, or where the stress is
// small, does not matter); refined cells are coarsened again once the kink has moved away (hysteresis in
// distance and size so that a mesh does not flip back and forth).
#pragma once

#include <vector>

namespace grainflow::fem {

/// A zero of gamma_dot between two sample points: where, |d gamma_dot / dx| and the
/// structural shear stress |s_p| there (the relaxation |gamma_dot| s_p / kappa of the dense law
/// has a kink of 2 |d gamma_dot / dx| |s_p| / kappa: a zero where the structural stress is
/// small, as in the oscillating tail ahead of a start-up layer, does not matter).
struct ShearRateZero {
  double x = 0, slope = 0, stress = 0;
};

/// The sign changes of gamma_dot along the samples (x increasing), located by linear
/// interpolation between the two samples that bracket each.
std::vector<ShearRateZero> shear_rate_zeros(const std::vector<double>& x, const std::vector<double>& gamma_dot,
                                            const std::vector<double>& shear_stress);

struct KinkRefinementRule {
  double tolerance = 1e-4;   // Discretization/Tolerance
  double gap = 1;            // the width of the domain
  double shear_rate = 1;     // the nominal shear rate U / gap
  double stress = 1;         // the steady shear stress at it (the tolerance's unit)
  /// The largest cell allowed within its own size of the zero z.
  double kink_cell_size(const ShearRateZero& z) const;
  /// [a, b] should be refined: a zero within distance b - a whose cell size it exceeds.
  bool refine(double a, double b, const std::vector<ShearRateZero>& zeros) const;
  /// The parent [a, b] of refined cells may replace them: no zero near it needs cells
  /// smaller than it (with the hysteresis of the constants in the source).
  bool may_coarsen(double a, double b, const std::vector<ShearRateZero>& zeros) const;
};

}  // namespace grainflow::fem

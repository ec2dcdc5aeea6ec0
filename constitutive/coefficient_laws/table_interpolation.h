// The one-dimensional rule of the `table` coefficient law (table.h): a coefficient along a
// line of nodes (the rates of one phi row in ln gamma_eq, or the rows at one rate in phi).
//
// Between nodes: the monotone piecewise-cubic Hermite interpolant of Steffen (1990, Astron.
// Astrophys. 239, 443), in the variable the scale names. It passes through every node, is C1,
// has no extremum between two nodes that the nodes do not have (so a positive coefficient
// stays positive and a monotone one monotone), and is local: a segment uses its two ends and
// at most one more node on each side. Its error is O(h^3) where the data are smooth (h the node
// spacing), against O(h^2) for the chord, so it follows the curvature of the steady stress
// in the jamming transition that chords in ln gamma_eq and phi cut across (docs/map.md, "The
// coefficient table"). With two nodes it is the chord.
// Outside [x_first, x_last] the line continues along the end tangent (the chord for two
// nodes): the law's extrapolation and the margin of its range check.
#pragma once

#include <vector>

namespace grainflow::constitutive {

enum class TableScale {
  Log,     // y > 0: interpolated in ln y (tau_p)
  Linear,  // y itself (1/tau_f, which may be 0)
  // ln|y| on a segment whose ends are non-zero with one sign (a piecewise power law when y is
  // a coefficient against gamma_eq, exponential in phi), only the neighbours of that sign
  // entering its slopes; y itself on a segment across a sign change or a zero (c1..c4).
  LogWhereOneSign,
};

/// y(t) through the nodes (x[i], y[i]), x strictly increasing, at least one node (one node:
/// the constant y[0]). Exact (the stored y) at a node.
double interpolate_line(const std::vector<double>& x, const std::vector<double>& y, double t, TableScale scale);

}  // namespace grainflow::constitutive

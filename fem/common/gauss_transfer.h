// Moving values stored at the Gauss points of a 1D mesh (the constitutive state of
// fem/common/quadrature_history.h) onto another mesh of the same interval, when the mesh
// changes during a run (Discretization/Transient refinement, docs/flow.md). No deal.II here.
//
// A cell's n_q Gauss values define the polynomial of degree n_q - 1 through them (the
// element's degree p, Gauss quadrature with p + 1 points). A new cell inside an old one
// (refinement) takes that polynomial at its own Gauss points: exact for data that is a
// polynomial of degree p on the old cell. A new cell that is the union of old cells
// (coarsening) takes the least-squares polynomial of degree p through all their Gauss values,
// weighted by the Gauss weights: the L2 projection of the old piecewise polynomial onto the
// new cell (the Gauss rule of the old cells integrates its square exactly), again exact for
// polynomial data. Any other overlap (not produced by nested refinement) evaluates, point by
// point, the polynomial of the old cell that contains the point.
#pragma once

#include <vector>

namespace grainflow::fem {

struct GaussLayout {
  std::vector<double> points, weights;  // the Gauss rule on [0, 1]
};

/// cells: vertices of the cells (cell i is [vertices[2 i], vertices[2 i + 1]]), in any order;
/// values: [(cell * n_q + q) * components + k]. Returns the values at the Gauss points of
/// `new_cells`, laid out the same way.
std::vector<double> transfer_gauss_values(const std::vector<double>& old_cells, const std::vector<double>& new_cells,
                                          const GaussLayout& gauss, int components, const std::vector<double>& values);

}  // namespace grainflow::fem

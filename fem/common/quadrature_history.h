// The state stored at quadrature points, separate from the material law (step-44): the
// constitutive state y and shear rate at t_n, the trial values of the step being solved, and
// the cell geometry evaluated once (the mesh does not change during a run).
#pragma once

#include <vector>

#include "constitutive/model.h"

namespace grainflow::fem {

struct QuadratureHistory {
  int n_q = 0;            // quadrature points per cell
  int dofs_per_cell = 0;
  // Geometry, one entry per point (index cell * n_q + q).
  std::vector<double> x, wJxW, k;  // position, weight(x) * JxW, k(x) of gamma_dot = u' - k u
  std::vector<double> phi, dphi;   // shape values and derivatives, [point * dofs_per_cell + i]
  std::vector<unsigned> dofs;      // [cell * dofs_per_cell + i]
  // Material at t_n and trial values at t_{n+1}.
  std::vector<constitutive::State> y, y_trial;
  std::vector<double> g, g_trial;  // gamma_dot
  std::vector<constitutive::Mat3> sigma, sigma_trial;
  std::size_t size() const { return x.size(); }
  std::size_t cells() const { return n_q ? x.size() / n_q : 0; }
};

}  // namespace grainflow::fem

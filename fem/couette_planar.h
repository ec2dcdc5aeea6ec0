// Planar Couette: plates at y = 0 (fixed) and y = H (moving at U(t) along x),
//   rho du/dt = d sigma_xy / dy,  gamma_dot = du/dy,  L = gamma_dot e_x (x) e_y.
#pragma once

#include "fem/couette_solver.h"

namespace grainflow::fem {

class PlanarCouette final : public CouetteSolver {
 public:
  PlanarCouette(const CouetteSettings& settings, const constitutive::Model& model, const ManufacturedTerms& mms = {});

 protected:
  /// Uniform, or graded geometrically toward the moving plate (where start-up layers form).
  void make_grid(dealii::Triangulation<1>& tria) const override;
  double weight(double) const override { return 1.0; }
  double curvature(double) const override { return 0.0; }
  /// Homogeneous shear (the steady state for a monotone flow curve).
  double steady_velocity(double y) const override { return wall_speed() * y / settings_.geometry.gap; }
  double steady_shear_rate(double) const override { return wall_speed() / settings_.geometry.gap; }

 private:
  double wall_speed() const { return settings_.boundary.wall_speed; }
};

}  // namespace grainflow::fem

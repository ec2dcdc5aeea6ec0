// Cylindrical Couette: inner cylinder R_i turning with surface speed U(t), outer R_o fixed,
// u = u_theta(r). Co-moving polar basis (docs/model.md, Zhang-Rauenzahn law): local simple shear at
// gamma_dot = r d(u/r)/dr = u' - u/r with local axes x = e_theta, y = e_r, and
//   rho du/dt = r^-2 d(r^2 sigma_rtheta)/dr.
// With a yield stress the steady flow localises in a band at the inner wall; `adaptive`
// refinement resolves it from the semi-analytic steady profile, `graded` grades toward R_i.
#pragma once

#include <memory>

#include "fem/common/steady_couette.h"
#include "fem/couette_solver.h"

namespace grainflow::fem {

class CylindricalCouette final : public CouetteSolver {
 public:
  CylindricalCouette(const CouetteSettings& settings, const constitutive::Model& model,
                     const ManufacturedTerms& mms = {});
  ~CylindricalCouette() override;

 protected:
  void make_grid(dealii::Triangulation<1>& tria) const override;
  double weight(double r) const override { return r; }
  double curvature(double r) const override { return 1.0 / r; }
  double steady_velocity(double r) const override { return steady_ ? steady_->velocity(r) : 0.0; }
  double steady_shear_rate(double r) const override { return steady_ ? steady_->shear_rate(r) : 0.0; }

 private:
  FlowCurve curve_;
  std::unique_ptr<SteadyCylindricalCouette> steady_;
};

}  // namespace grainflow::fem

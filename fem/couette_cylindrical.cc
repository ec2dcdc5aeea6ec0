#include "fem/couette_cylindrical.h"

#include <deal.II/grid/grid_generator.h>

namespace grainflow::fem {

CylindricalCouette::CylindricalCouette(const CouetteSettings& settings, const constitutive::Model& model,
                                       const ManufacturedTerms& mms)
    : CouetteSolver(settings, model, mms), curve_(model, settings.material.volume_fraction) {
  const bool need_steady = settings.boundary.initial_steady || settings.discretization.refinement == Refinement::adaptive;
  if (need_steady && !mms.initial_velocity)
    steady_ = std::make_unique<SteadyCylindricalCouette>(curve_, settings.geometry.inner_radius,
                                                         settings.geometry.outer_radius, settings.boundary.wall_speed);
}

CylindricalCouette::~CylindricalCouette() = default;

void CylindricalCouette::make_grid(dealii::Triangulation<1>& tria) const {
  const auto& d = settings_.discretization;
  const double a = settings_.geometry.inner_radius, b = settings_.geometry.outer_radius;
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {mesh_steps(a, b, d, true)},
                                                    dealii::Point<1>(a), dealii::Point<1>(b));
}

}  // namespace grainflow::fem

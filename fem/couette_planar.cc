#include "fem/couette_planar.h"

#include <deal.II/grid/grid_generator.h>

namespace grainflow::fem {

PlanarCouette::PlanarCouette(const CouetteSettings& settings, const constitutive::Model& model,
                             const ManufacturedTerms& mms)
    : CouetteSolver(settings, model, mms) {}

void PlanarCouette::make_grid(dealii::Triangulation<1>& tria) const {
  const auto& d = settings_.discretization;
  const double H = settings_.geometry.gap;
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {mesh_steps(0.0, H, d, false)},
                                                    dealii::Point<1>(0.0), dealii::Point<1>(H));
}

}  // namespace grainflow::fem

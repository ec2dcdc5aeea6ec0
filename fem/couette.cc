#include "fem/couette.h"

#include "fem/couette_cylindrical.h"
#include "fem/couette_planar.h"

namespace grainflow::fem {

std::unique_ptr<CouetteSolver> make_couette_solver(const CouetteSettings& settings, const constitutive::Model& model,
                                                   const ManufacturedTerms& mms) {
  if (settings.geometry.type == CouetteGeometry::cylindrical)
    return std::make_unique<CylindricalCouette>(settings, model, mms);
  return std::make_unique<PlanarCouette>(settings, model, mms);
}

CouetteResult run_couette(const CouetteSettings& settings, const constitutive::Model& model,
                          const ManufacturedTerms& mms) {
  return make_couette_solver(settings, model, mms)->run();
}

}  // namespace grainflow::fem

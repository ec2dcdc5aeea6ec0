#include "fem/couette.h"

#include "fem/couette_cylindrical.h"
#include "fem/couette_planar.h"
#include "fem/couette_solver.h"

#include <algorithm>
#include <cmath>

#include "fem/common/couette_settings.h"

namespace grainflow::fem {

std::unique_ptr<CouetteSolver> make_couette_solver(const CouetteSettings& settings, const constitutive::Model& model,
                                                   const ManufacturedTerms& mms) {
  if (settings.geometry.type == CouetteGeometry::cylindrical)
    return std::make_unique<CylindricalCouette>(settings, model, mms);
  return std::make_unique<PlanarCouette>(settings, model, mms);
}

// Error-controlled runs estimate their error by a companion run at kCompanionRatio times the
// tolerance (no files): the achieved error is proportional to the tolerance
// (fem/couette_solver.cc, controlled_step), so the two differ by (ratio - 1) times the error of
// the run asked for. It costs about 1/sqrt(ratio) of the run (steps ~ Tolerance^-1/2): at 9,
// a third (measured on the dense cylindrical reversal at 1e-4: 14 % less in all than at 4, the
// ratio used before; the estimate within 0.58 ... 1.32 x the error on every benchmark scene at
// 1e-2 ... 1e-4, and within 3 x on the three verification problems of the tests).
namespace {
constexpr double kCompanionRatio = 9.0;
// The finer companion (below) at Tolerance / 4: it costs about twice the run (at 1 / 9, three
// times), and it is used only at loose tolerances, where the proportionality is weakest.
constexpr double kFinerCompanionRatio = 0.25;
}

CouetteResult run_couette(const CouetteSettings& settings, const constitutive::Model& model,
                          const ManufacturedTerms& mms) {
  auto solver = make_couette_solver(settings, model, mms);
  if (!(settings.discretization.tolerance > 0)) return solver->run();
  // Cells from the tolerance: the companion is the run its own tolerance gives, so its space
  // error too is ratio times this run's (both ~ Tolerance) and the estimate covers both. Where
  // the law needs the wall layer and neither this run's mesh nor the looser companion's has one
  // (loose tolerances: the bulk's wall cell is small enough by the rule), the error the missing
  // layer leaves is the same in both and a looser companion would not see it (the dense-law
  // reversals at 1e-2: estimate 0.10 x the error). There the companion is the finer run at
  // Tolerance / 4, whose mesh has the layer.
  const double tol = settings.discretization.tolerance;
  double ratio = kCompanionRatio;
  if (settings.discretization.cells_from_tolerance) {
    const auto type = settings.geometry.type;
    if (uses_wall_layer(settings, model) && mesh_for_tolerance(tol, type).wall_cells == 0 &&
        mesh_for_tolerance(kCompanionRatio * tol, type).wall_cells == 0 &&
        mesh_for_tolerance(kFinerCompanionRatio * tol, type).wall_cells > 0)
      ratio = kFinerCompanionRatio;
  }
  CouetteSettings loose = settings;
  loose.discretization.tolerance *= ratio;
  // Its steps follow its own tolerance alone: the largest step scales like the rest (steps ~
  // Tolerance^-1/2), so where the steps of this run are capped the companion's differ too; it
  // is interpolated at this run's step ends. The output times cap this run's steps as well
  // (steps end on them), and the companion has none: its largest step is sqrt(ratio) times
  // the smaller of the two caps. Without it, on a scene whose steps the output interval caps,
  // the companion's error is not ratio times this run's and the estimate is too large
  // (the manufactured solution with U = 1 at 1e-3, Interval 0.05, the companion then at 4 x
  // Tolerance: 7.6 x the error; 3.0 with it).
  double largest = loose.discretization.time_step;
  if (settings.output.interval > 0) largest = std::min(largest, settings.output.interval);
  loose.discretization.time_step = largest * std::sqrt(ratio);
  if (settings.discretization.cells_from_tolerance)
    use_mesh_for_tolerance(loose.discretization, loose.discretization.tolerance, settings.geometry.type);
  loose.output.directory.clear();
  loose.output.interval = 0;
  loose.output.profiles_at.clear();
  loose.output.progress = false;
  const CouetteResult companion = make_couette_solver(loose, model, mms)->run();
  solver->set_companion(companion.wall, ratio);
  CouetteResult r = solver->run();
  r.stats.estimate_seconds = companion.stats.run_seconds;
  r.stats.run_seconds += companion.stats.run_seconds;
  return r;
}

}  // namespace grainflow::fem

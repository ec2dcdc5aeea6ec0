// What a Couette scene asks for: geometry, wall motion, material, discretisation, output.
// Declared as plain SectionSpecs (the CLI builds the ParameterHandler from them) and parsed
// into one struct per concern, as in step-44. No deal.II here.
#pragma once

#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/shear_history.h"
#include "constitutive/integrators/integrator.h"
#include "constitutive/point_driver/loading_path.h"

namespace grainflow::fem {

enum class CouetteGeometry { planar, cylindrical };

struct GeometrySettings {
  CouetteGeometry type = CouetteGeometry::planar;
  double gap = 1.0;           // planar: H
  double inner_radius = 1.0;  // cylindrical: R_i (the moving wall)
  double outer_radius = 2.0;  // cylindrical: R_o (fixed)
  double lower() const { return type == CouetteGeometry::planar ? 0.0 : inner_radius; }
  double upper() const { return type == CouetteGeometry::planar ? gap : outer_radius; }
};

struct BoundarySettings {
  std::string protocol = "startup";  // startup | reversal | cessation | rate_step
  double wall_speed = 1.0;           // U [length/time]
  double switch_time = 1.0;          // [time]
  double end_time = 2.0;             // [time]
  double rate_factor = 1.0;          // rate_step: U, then rate_factor U
  bool initial_steady = false;       // false: rest; true: steady flow at U
  /// The history with shear rate 1: U(t) = wall_speed * shear_rate_at(shape, t).
  ShearHistory shape() const;
};

/// How the Boundary section spells the wall's shear history (common/shear_history.h).
const ShearHistoryKeys& boundary_keys();

struct MaterialSettings {
  double density = 1.0;          // rho [mass/length^3]
  double volume_fraction = 0.6;  // phi at t = 0
  ParameterValues values;        // the whole Material section (create_model reads it)
};

enum class Refinement { uniform, graded, adaptive };
enum class WallLayer { automatic, always, never };

struct DiscretizationSettings {
  int cells = 32;
  // Cells = 0 in the scene: the mesh follows the tolerance (mesh_for_tolerance), and the
  // error estimate's companion run takes the mesh of its own tolerance.
  bool cells_from_tolerance = false;
  int degree = 2;
  double time_step = 1e-2;
  Refinement refinement = Refinement::uniform;
  double grading = 10.0;      // graded: largest / smallest cell
  // Cells = 0 (mesh_for_tolerance): the first wall_cells cells (of `cells`) grow from the
  // moving wall, the first wall_cell x the gap, by wall_ratio; the rest is the graded mesh.
  int wall_cells = 0;
  double wall_cell = 0, wall_ratio = 1;
  // Cells = 0: whether the wall layer and the resolved first step after a jump are used:
  // automatic: where the law needs them (fem::needs_wall_layer; the solver then sets always or
  // never); always / never: regardless of the law (the benchmark's check; not a scene key).
  WallLayer wall_layer = WallLayer::automatic;
  int adaptive_cycles = 3;    // adaptive: cycles on the steady profile
  int switch_substeps = 20;   // first step after a jump is time_step / 2^switch_substeps
  // > 0: error-controlled steps (fem/common/step_control.h, CouetteSolver::controlled_step)
  // for a wall-stress error of about tolerance * the steady stress; time_step the largest.
  // 0: fixed steps of time_step.
  double tolerance = 0;
  // With a tolerance: the mesh follows the zeros of gamma_dot during the run (refined around
  // them, coarsened back behind them; fem/common/transient_refinement.h). false: the mesh is
  // fixed during the run.
  bool transient_refinement = false;
  // Newton matrix from one extra stress update per point instead of the consistent tangent
  // (the baseline of benchmarks/fem_work_precision; not a scene key).
  bool difference_tangent = false;
};

/// Cells of a graded (Grading 4) Q3 mesh whose space error of the wall stress stays below
/// `tolerance` on the reversal scenes of benchmarks/fem_work_precision: C tolerance^(-1/4), the
/// fourth order of Q3 (measured 3.4-3.5 on both geometries, docs/flow.md), C from the run that
/// just meets 1e-4. The cylindrical start-up from rest needs about three times the planar cells
/// (the wall layers of the start and of the reversal form on the curved inner wall).
int cells_for_tolerance(double tolerance, CouetteGeometry type);

/// The mesh Cells = 0 runs on (docs/flow.md, "Error-controlled steps"): cells_for_tolerance's
/// Grading-4 mesh (the bulk) with its moving-wall cell replaced by a wall layer of cells growing
/// geometrically (ratio kWallRatio) from wall_cell_for_tolerance. The layer that a jump of the
/// wall speed starts leaves an error of about 1/40 of the wall cell over the gap in the dense
/// law's wall stress (its structure remembers the strain of the first instants), whatever the
/// bulk. The solver keeps the layer only where the law needs it (fem::needs_wall_layer).
struct ToleranceMesh {
  int cells = 0;       // in all
  double grading = 1;  // of the bulk: largest / smallest cell
  int wall_cells = 0;  // of the wall layer (0: none, the bulk's wall cell is small enough)
  double wall_cell = 1;  // the moving-wall cell over the gap
  double wall_ratio = 1;  // of neighbouring cells in the wall layer
};
ToleranceMesh mesh_for_tolerance(double tolerance, CouetteGeometry type);
/// Puts mesh_for_tolerance's mesh into d (Refinement graded).
void use_mesh_for_tolerance(DiscretizationSettings& d, double tolerance, CouetteGeometry type);
/// The moving-wall cell over the gap that mesh_for_tolerance allows at most.
double wall_cell_for_tolerance(double tolerance);

struct OutputSettings {
  std::string directory;            // empty: nothing written
  double interval = 0.0;            // wall.csv and VTU every interval (0: every step, no VTU)
  std::vector<double> profiles_at;  // times of profiles.csv rows (hit exactly)
  bool vtu = true;
  bool progress = true;
};

struct CouetteSettings {
  GeometrySettings geometry;
  BoundarySettings boundary;
  MaterialSettings material;
  DiscretizationSettings discretization;
  constitutive::IntegrationSettings integration;  // the stress update over each coupled step
  OutputSettings output;
};

/// Geometry, Boundary, Material (model, law and their keys, Density, Volume fraction),
/// Discretization, Integration (Method, Tolerance of the stress update), Output.
std::vector<SectionSpec> couette_sections();

/// Parses the six sections into settings; throws InputError naming the key.
CouetteSettings parse_couette_settings_from(const ParameterValues& geometry, const ParameterValues& boundary,
                                            const ParameterValues& material, const ParameterValues& discretization,
                                            const ParameterValues& integration, const ParameterValues& output);

/// Same, with `section(path)` giving each section (app::Scene::section).
template <typename SectionLookup>
CouetteSettings parse_couette_settings(const SectionLookup& section) {
  return parse_couette_settings_from(section("Geometry"), section("Boundary"), section("Material"),
                                     section("Discretization"), section("Integration"), section("Output"));
}


}  // namespace grainflow::fem

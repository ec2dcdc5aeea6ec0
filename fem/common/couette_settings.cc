#include "fem/common/couette_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "constitutive/parameters.h"

namespace grainflow::fem {

namespace {
// cells_for_tolerance: C such that C 1e-4^(-1/4) graded Q3 cells meet 1e-4 on the benchmark's
// reversal scenes (docs/flow.md, "Error-controlled steps").
constexpr double kPlanarCells = 1.0, kCylindricalCells = 2.8;
// wall_cell_for_tolerance: the moving-wall cell over the gap is kWallCell x Tolerance. The
// dense-law start-up's wall stress has an error of ~0.025 x the wall cell over the gap (measured
// 1e-3 at 0.045, 3e-5 at 1e-3, 7e-6 at 3e-4 on meshes of ratio 1.3; docs/flow.md, Known
// limits), its reversal from the steady state ~0.1 x (benchmark scenes 5 and 6 at 1e-4: 3.8 and
// 6.4 x the tolerance with 30, 1.3 and 1.7 x with 8). kWallRatio: the growth of the layer;
// it is the wall cell that sets the error: on benchmark scene 3 at 1e-4 ratios 1.3, 1.6, 2, 3
// give 21, 16, 14, 13 cells, errors 1.54, 1.55, 1.55, 1.56 x 1e-4 and the same steps (1598 ...
// 1590), docs/flow.md; 2 keeps neighbouring Q3 cells within a factor 2.
constexpr double kWallCell = 8.0, kWallRatio = 2.0, kBulkGrading = 4.0;
// Not below 1e-4 of the gap: on 3e-5 (the rule at 1e-6) the dense-law cessation's wall stress
// moved by 5e-4 of the peak at Tolerance 4e-6 against 1.2e-4 and a whole-gap ratio-1.3 mesh of
// 3e-5 (docs/flow.md, Known limits; not understood), while 1e-4 agrees with both to 4e-6.
constexpr double kSmallestWallCell = 1e-4;

// The first of `cells` geometrically graded cells (largest / smallest = grading) over the gap.
double first_cell(int cells, double grading) {
  const double q = cells > 1 ? std::pow(grading, 1.0 / (cells - 1)) : 1.0;
  return cells > 1 ? (q - 1) / (std::pow(q, cells) - 1) : 1.0;
}
}  // namespace

const ShearHistoryKeys& boundary_keys() {
  static const ShearHistoryKeys k = [] {
    ShearHistoryKeys k;
    k.section = "Boundary";
    k.kinds = {"startup", "reversal", "cessation", "rate_step"};
    k.defaults = ShearHistory{};  // startup, switch at 1, end at 2
    k.rate_key = "Wall speed";
    k.rate_doc = "U: speed of the moving wall (planar: top plate in x; cylindrical: inner surface, along e_theta) "
                 "[length/time]";
    k.protocol_doc = "wall motion: startup (U for t > 0), reversal (U, then -U after Switch time), cessation (U, then 0), "
                     "rate_step (U, then Rate factor * U)";
    k.switch_doc = "time of the reversal, cessation or rate step [time]";
    k.end_time_lower = 1e-300;
    return k;
  }();
  return k;
}

ShearHistory BoundarySettings::shape() const {
  ShearHistory p;
  p.kind = protocol;
  p.shear_rate = 1.0;
  p.switch_time = switch_time;
  p.end_time = end_time;
  p.rate_factor = rate_factor;
  return p;
}

std::vector<SectionSpec> couette_sections() {
  using K = PatternKind;
  const double inf = 1e300;
  SectionSpec geometry{"Geometry",
                       {{"Type", "planar", K::Selection, 0, 0, "planar|cylindrical",
                         "planar: plates at y = 0 (fixed) and y = Gap (moving in x); cylindrical: inner "
                         "cylinder (moving) and outer cylinder (fixed)"},
                        {"Gap", "1", K::Double, 1e-300, inf, "", "planar gap H [length]"},
                        {"Inner radius", "1", K::Double, 1e-300, inf, "", "cylindrical: R_i, the moving wall [length]"},
                        {"Outer radius", "2", K::Double, 1e-300, inf, "", "cylindrical: R_o, fixed [length]"}}};
  SectionSpec boundary{"Boundary", shear_history_parameters(boundary_keys())};
  boundary.entries.push_back({"Initial state", "rest", K::Selection, 0, 0, "rest|steady",
                              "rest: u = 0 and zero stress; steady: the steady flow at wall speed U (planar: homogeneous "
                              "shear; cylindrical: the semi-analytic steady profile)"});

  SectionSpec material = constitutive::material_section();
  material.entries.push_back({"Density", "1", K::Double, 0, inf, "", "mass density rho of the material [mass/length^3]"});

  SectionSpec discretization{
      "Discretization",
      {{"Cells", "32", K::Integer, 0, 1e6, "",
        "number of cells across the gap (before adaptive refinement); 0: the mesh from Tolerance (C Tolerance^(-1/4) "
        "graded cells and, for laws whose memory fades with strain such as dense, a layer at the moving wall from 8 "
        "Tolerance of the gap; replaces Refinement and Grading; for Degree 3, docs/flow.md)"},
       {"Degree", "2", K::Integer, 1, 6, "", "polynomial degree of the continuous Lagrange velocity element"},
       {"Time step", "0.01", K::Double, 1e-300, inf, "", "time step (BDF2 momentum, SDIRK2 stress) [time]"},
       {"Refinement", "uniform", K::Selection, 0, 0, "uniform|graded|adaptive",
        "uniform cells; graded: geometric grading toward the moving wall (ratio `Grading`); adaptive: "
        "`Adaptive cycles` Kelly cycles on the steady profile (resolves a shear band)"},
       {"Grading", "10", K::Double, 1, 1e6, "", "graded mesh: largest / smallest cell [-]"},
       {"Adaptive cycles", "3", K::Integer, 0, 20, "", "adaptive mesh: refinement cycles (30 % of cells each)"},
       {"Switch substeps", "20", K::Integer, 0, 40, "",
        "after a jump of the wall speed the first step is Time step / 2^n, then steps double"},
       {"Tolerance", "0", K::Double, 0, 0.1, "",
        "0: fixed steps of Time step; > 0: error-controlled steps (BDF2 with Milne's estimate of the local error "
        "of the wall stresses, per unit step since the last jump, PI control, rejection; Time step the largest) "
        "for an error of the wall stresses of about Tolerance times max(steady wall stress at U, |stress|); "
        "wall.csv then has the columns time_step and wall_stress_error_estimate (from a companion run at 9 x "
        "Tolerance, or at Tolerance / 4 where the wall layer the law needs is missing from both meshes); 0 or "
        "1e-8 ... 0.1 [-]"},
       {"Transient refinement", "false", K::Bool, 0, 0, "",
        "with a Tolerance: refine the mesh during the run around the moving zeros of gamma_dot (where a "
        "rate-dependent relaxation such as the dense law's has a kink; cells shrink with the Tolerance) and "
        "coarsen it back behind them; the cells of Cells/Refinement are the coarsest (docs/flow.md)"}}};
  // The stress update of each coupled step: the point driver's Integration section without
  // its Time step (the step is the coupled one) and with implicit as the default (SDIRK2 has
  // the order and L-stability of the BDF2 momentum step and an analytic consistent tangent).
  SectionSpec integration = constitutive::integration_section();
  std::vector<ParameterSpec> integration_keys;
  for (auto e : integration.entries) {
    if (e.name == "Time step") continue;
    if (e.name == "Method") {
      e.default_value = "implicit";
      e.doc =
          "stress update over each coupled step: implicit (SDIRK2, analytic consistent tangent) | exact (matrix "
          "exponential / 4th-order Magnus, affine laws) | cvode (to Tolerance) | auto (exact where the rate is "
          "affine, else cvode); exact and cvode differentiate their step for the Newton matrix";
    }
    integration_keys.push_back(e);
  }
  integration.entries = integration_keys;
  SectionSpec output{
      "Output",
      {{"Interval", "0", K::Double, 0, inf, "", "time between rows of wall.csv and VTU frames (0: every step, no VTU)"},
       {"Profiles at", "", K::DoubleList, 0, inf, "", "times at which profiles.csv gets a profile (hit exactly)"},
       {"VTU", "true", K::Bool, 0, 0, "", "write a VTU/PVD series for ParaView every Interval"}}};
  return {geometry, boundary, material, discretization, integration, output};
}

CouetteSettings parse_couette_settings_from(const ParameterValues& geometry, const ParameterValues& boundary,
                                            const ParameterValues& material, const ParameterValues& discretization,
                                            const ParameterValues& integration, const ParameterValues& output) {
  CouetteSettings s;
  s.geometry.type = geometry.text("Type") == "cylindrical" ? CouetteGeometry::cylindrical : CouetteGeometry::planar;
  s.geometry.gap = geometry.real("Gap");
  s.geometry.inner_radius = geometry.real("Inner radius");
  s.geometry.outer_radius = geometry.real("Outer radius");
  if (s.geometry.type == CouetteGeometry::cylindrical && !(s.geometry.outer_radius > s.geometry.inner_radius))
    throw InputError("Geometry/Outer radius must exceed Geometry/Inner radius");

  const ShearHistory wall = parse_shear_history(boundary, boundary_keys());
  s.boundary.protocol = wall.kind;
  s.boundary.wall_speed = wall.shear_rate;
  s.boundary.switch_time = wall.switch_time;
  s.boundary.end_time = wall.end_time;
  s.boundary.rate_factor = wall.rate_factor;
  s.boundary.initial_steady = boundary.text("Initial state") == "steady";
  check_shear_history(s.boundary.shape(), "Boundary");

  s.material.values = material;
  s.material.density = material.real("Density");
  s.material.volume_fraction = material.real("Volume fraction");
  if (!(s.material.density > 0))
    throw InputError("Material/Density must be positive (use a small value, e.g. 1e-9, for the quasi-static limit)");

  auto& d = s.discretization;
  d.cells = int(discretization.integer("Cells"));
  d.degree = int(discretization.integer("Degree"));
  d.time_step = discretization.real("Time step");
  const std::string r = discretization.text("Refinement");
  d.refinement = r == "graded" ? Refinement::graded : r == "adaptive" ? Refinement::adaptive : Refinement::uniform;
  d.grading = discretization.real("Grading");
  d.adaptive_cycles = int(discretization.integer("Adaptive cycles"));
  d.switch_substeps = int(discretization.integer("Switch substeps"));
  d.tolerance = discretization.real("Tolerance");
  // Below 1e-8 Newton's stopping residual (1e-3 Tolerance of the steady stress) nears the
  // round-off of the residual rows just after a jump; 1e-7 is the smallest measured
  // (the benchmark's references, docs/flow.md).
  if (!(d.tolerance == 0 || (d.tolerance >= 1e-8 && d.tolerance <= 0.1)))
    throw InputError("Discretization/Tolerance must be 0 (fixed steps) or lie in [1e-8, 0.1] (below 1e-8 the "
                     "wall stress cannot be solved to the accuracy the error control needs)");
  d.transient_refinement = discretization.boolean("Transient refinement");
  if (d.transient_refinement && !(d.tolerance > 0))
    throw InputError("Discretization/Transient refinement needs Discretization/Tolerance > 0");
  if (d.cells == 0) {
    if (!(d.tolerance > 0))
      throw InputError("Discretization/Cells = 0 (cells chosen from the tolerance) needs Discretization/Tolerance > 0");
    d.cells_from_tolerance = true;
    use_mesh_for_tolerance(d, d.tolerance, s.geometry.type);
  }

  s.integration.method = integration.text("Method");
  s.integration.tolerance = integration.real("Tolerance");
  if (!(s.integration.tolerance > 0 && s.integration.tolerance < 1))
    throw InputError("Integration/Tolerance must lie in (0, 1)");
  // One integration step per coupled step: no sub-steps inside it.
  s.integration.time_step = std::numeric_limits<double>::infinity();

  s.output.interval = output.real("Interval");
  s.output.profiles_at = output.reals("Profiles at");
  s.output.vtu = output.boolean("VTU");
  return s;
}

int cells_for_tolerance(double tolerance, CouetteGeometry type) {
  const double c = type == CouetteGeometry::cylindrical ? kCylindricalCells : kPlanarCells;
  return std::max(6, int(std::ceil(c * std::pow(tolerance, -0.25))));
}

double wall_cell_for_tolerance(double tolerance) { return std::max(kWallCell * tolerance, kSmallestWallCell); }

ToleranceMesh mesh_for_tolerance(double tolerance, CouetteGeometry type) {
  ToleranceMesh m;
  m.cells = cells_for_tolerance(tolerance, type);
  m.grading = kBulkGrading;
  const double bulk_wall = first_cell(m.cells, m.grading), wall = wall_cell_for_tolerance(tolerance);
  m.wall_cell = bulk_wall;
  if (bulk_wall <= wall) return m;
  // Layer cells wall, wall q, ... up to the last below the bulk's wall cell, which they replace.
  m.wall_ratio = kWallRatio;
  m.wall_cells = int(std::ceil(std::log(bulk_wall / wall) / std::log(kWallRatio)));
  m.wall_cell = wall;
  m.cells += m.wall_cells;
  return m;
}

void use_mesh_for_tolerance(DiscretizationSettings& d, double tolerance, CouetteGeometry type) {
  const ToleranceMesh m = mesh_for_tolerance(tolerance, type);
  d.cells = m.cells;
  d.refinement = Refinement::graded;
  d.grading = m.grading;
  d.wall_cells = m.wall_cells;
  d.wall_cell = m.wall_cell;
  d.wall_ratio = m.wall_ratio;
}

}  // namespace grainflow::fem

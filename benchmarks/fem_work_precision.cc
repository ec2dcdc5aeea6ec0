// Work-precision of the Couette solvers (docs/flow.md, "Work-precision"): the error of the
// moving wall's stress against a converged reference versus CPU time, for
//   controlled: error-controlled steps (Discretization/Tolerance = 1e-2 ... 1e-6) on the mesh
//            the tolerance gives (Cells = 0: fem::mesh_for_tolerance, Q3, graded), with the
//            achieved error over the tolerance and the run's own estimate (wall.csv's
//            wall_stress_error_estimate, both walls) over the achieved error (both walls);
//            its time includes the companion run of the estimate; "layer on/off": the same
//            at 1e-2 ... 1e-4 with the moving-wall layer the other way from what
//            fem::needs_wall_layer chose (one repeat),
//   reduced: the best fixed-step path before error control (Q2, second order in time, mesh
//            graded toward the moving wall; cells grow like dt^(-2/3) so the O(h^3) space
//            error follows the O(dt^2) time error),
//   plain:   uniform Q1 refinement of mesh and step together (h and dt halved each level),
// and the ratios of their times at equal error (log-log interpolation). Times are CPU seconds
// of the solver's thread, medians of 3 repeats (1 with --quick).
// Scenes (main()): co-rotational Jeffreys (c1 = -0.5, c2 = 2, c3 = 0.1, c4 = 0.2, tau = 1)
// planar reversal from the steady state and cylindrical start-up from rest + reversal; the
// dense law (examples/flow/cylindrical_band.prm) planar and cylindrical start-up + cessation,
// planar reversal from the steady state and cylindrical start-up + reversal.
// rho = 1, U = 1 switched at t = 1, end 3. Error: max over t = 0.125 k (t > 0) of
// |s - s_ref| / max |s_ref| at the moving wall. The reference: see main().
//
// Build: cmake --build build --target fem_work_precision;
// run: build/fem_work_precision [--quick | --newton] [--scenes 356] (the scenes to run, by number)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "benchmarks/work_precision.h"
#include "constitutive/model.h"
#include "fem/couette.h"

using namespace grainflow;
using Overrides = std::map<std::string, std::string>;
using benchmarks::time_at;

namespace {

struct Run {
  std::vector<double> t, s, fixed;  // the moving and the fixed wall's stress
  double seconds = 0, estimate = 0;  // estimate: largest wall_stress_error_estimate at the samples
  long steps = 0, rejected = 0, newton_iterations = 0, stress_updates = 0;
  int cells = 0;
  bool wall_layer = false;  // Cells = 0: the moving-wall layer was used (fem::needs_wall_layer)
};

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One run; with repeats > 1 the run time is the median of that many runs. mesh_tolerance > 0
// (with Cells = 0): on the mesh of that tolerance instead of the run's own (the mesh check).
// wall_layer: Cells = 0's moving-wall layer where the law needs it (automatic) or forced.
Run run(const Overrides& o, int repeats = 1, bool difference_tangent = false, double mesh_tolerance = 0,
        fem::WallLayer wall_layer = fem::WallLayer::automatic) {
  std::map<std::string, ParameterValues> sec;
  for (const auto& spec : fem::couette_sections()) {
    ParameterValues v(spec.path);
    for (const auto& e : spec.entries) v.set(e.name, e.default_value);
    sec[spec.path] = v;
  }
  for (const auto& [k, v] : o) sec[k.substr(0, k.find('/'))].set(k.substr(k.find('/') + 1), v);
  auto settings = fem::parse_couette_settings_from(sec["Geometry"], sec["Boundary"], sec["Material"],
                                                   sec["Discretization"], sec["Integration"], sec["Output"]);
  settings.output.progress = false;
  settings.discretization.difference_tangent = difference_tangent;
  if (mesh_tolerance > 0) fem::use_mesh_for_tolerance(settings.discretization, mesh_tolerance, settings.geometry.type);
  settings.discretization.wall_layer = wall_layer;
  const auto model = constitutive::create_model(sec["Material"]);
  std::vector<double> seconds;
  fem::CouetteResult r;
  for (int k = 0; k < repeats; ++k) {
    // CPU time of this thread (the solver is serial): on a shared machine the wall time of a
    // run counts the other processes too, its CPU time is what one core spends on it.
    const double cpu0 = thread_cpu_seconds();
    r = fem::run_couette(settings, *model);
    seconds.push_back(thread_cpu_seconds() - cpu0);
  }
  Run out;
  out.seconds = median(seconds);
  out.steps = r.stats.steps;
  out.rejected = r.stats.rejected_steps;
  out.newton_iterations = r.stats.newton_iterations;
  out.stress_updates = r.stats.stress_updates;
  out.cells = r.stats.cells;
  out.wall_layer = r.stats.wall_layer;
  for (const auto& w : r.wall)
    if (w.row && w.t > 0 && std::abs(w.t / 0.125 - std::round(w.t / 0.125)) < 1e-9) {
      out.t.push_back(w.t);
      out.s.push_back(fem::CouetteResult::moving(w, settings.geometry.type));
      out.fixed.push_back(settings.geometry.type == fem::CouetteGeometry::planar ? w.s_lower : w.s_upper);
      out.estimate = std::max(out.estimate, w.error_estimate);
    }
  return out;
}

double peak(const Run& ref) {
  double scale = 0;
  for (const double s : ref.s) scale = std::max(scale, std::abs(s));
  return scale;
}

// Relative error of the moving wall's stress; with both_walls, of both (what the estimate is of).
double error(const Run& a, const Run& ref, bool both_walls = false) {
  double e = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i)
    for (std::size_t j = 0; j < ref.t.size(); ++j)
      if (std::abs(a.t[i] - ref.t[j]) < 1e-9) {
        e = std::max(e, std::abs(a.s[i] - ref.s[j]));
        if (both_walls) e = std::max(e, std::abs(a.fixed[i] - ref.fixed[j]));
      }
  return e / peak(ref);
}

// Second-order Richardson extrapolation of two runs at dt and dt / 2 on the same mesh.
Run richardson(const Run& coarse, const Run& fine) {
  Run r = fine;
  for (std::size_t i = 0; i < r.s.size(); ++i) r.s[i] = (4 * fine.s[i] - coarse.s[i]) / 3;
  return r;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// The Newton matrix: the consistent tangent the integration step returns with the stress
// against one extra stress update per point (the one-sided difference in gamma_dot), on one
// rung of the reduced ladder, alternating, medians of the repeats.
void newton_matrix_line(const std::string& type, const Overrides& o, int repeats) {
  std::vector<double> ta, td;
  Run a, d;
  for (int k = 0; k < repeats; ++k) {
    a = run(o);
    d = run(o, 1, true);
    ta.push_back(a.seconds);
    td.push_back(d.seconds);
  }
  std::printf("%s Newton matrix (Q2, 20 graded, dt 0.005, median of %d): analytic tangent %.3f s, %ld Newton "
              "iterations, %ld stress updates; one extra update %.3f s, %ld iterations, %ld updates; ratio %.2f; "
              "wall stresses differ by %.1e\n",
              type.c_str(), repeats, median(ta), a.newton_iterations, a.stress_updates, median(td), d.newton_iterations,
              d.stress_updates, median(td) / median(ta), error(a, d));
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line into a log (the full run takes minutes)
  for (int a = 1; a < argc; ++a)
    if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0) {
      std::printf("usage: fem_work_precision [--quick | --newton] [--scenes 123456]\n"
                  "  Work-precision of the Couette solvers (docs/flow.md, Work-precision): the moving wall's\n"
                  "  stress error against a converged reference versus CPU seconds of the solver's thread.\n"
                  "  --quick      one repeat, Tolerance 1e-2 ... 1e-4, three fixed-step levels, reference 1e-6\n"
                  "  --newton     only the Newton-matrix line (analytic against difference tangent)\n"
                  "  --scenes S   the scenes to run, by number: 1 planar Jeffreys reversal, 2 cylindrical\n"
                  "               Jeffreys start-up + reversal, 3 / 4 planar / cylindrical dense-law cessation,\n"
                  "               5 / 6 planar / cylindrical dense-law reversal (default 123456)\n");
      return 0;
    }
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool newton_only = argc > 1 && std::strcmp(argv[1], "--newton") == 0;  // only the Newton-matrix line
  std::string only = "123456";
  for (int a = 1; a + 1 < argc; ++a)
    if (std::strcmp(argv[a], "--scenes") == 0) only = argv[a + 1];
  const int repeats = quick ? 1 : 3;
  const Overrides common = {{"Material/Density", "1"}, {"Boundary/Switch time", "1"}, {"Boundary/End time", "3"},
                            {"Output/Interval", "0.125"}, {"Output/VTU", "false"}};
  // Co-rotational Jeffreys (affine, constant coefficients, Wi = 1).
  const Overrides jeffreys = {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"},
                              {"Material/c2", "2"}, {"Material/c3", "0.1"}, {"Material/c4", "0.2"},
                              {"Material/tau_p", "1"}, {"Material/tau_f", "inf"}};
  // The dense law (tau_p = kappa / gamma_eq: a yield stress 0.5, steady s = 0.5 (1 + gamma_dot),
  // examples/flow/cylindrical_band.prm): stiff, rate-dependent, a rigid zone in the wide gap.
  const Overrides dense = {{"Material/Coefficient law", "dense"}, {"Material/c1", "0"},
                           {"Material/c2", "2"}, {"Material/c3", "0"}, {"Material/c4", "2"},
                           {"Material/kappa", "1"}, {"Material/tau_f", "inf"},
                           {"Material/gamma_min", "1e-6"}};
  struct Scene {
    std::string name, type;
    Overrides material, boundary;
  };
  // The Jeffreys cylindrical scene starts from rest: its flow curve is not monotone, so the
  // semi-analytic steady profile misses the wall speed (docs/flow.md, Known limits).
  const std::vector<Scene> scenes = {
      {"planar reversal (Jeffreys, from steady)", "planar", jeffreys,
       {{"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"}}},
      {"cylindrical start-up + reversal (Jeffreys, from rest)", "cylindrical", jeffreys,
       {{"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "rest"}}},
      {"planar start-up + cessation (dense law, from rest)", "planar", dense,
       {{"Boundary/Protocol", "cessation"}, {"Boundary/Initial state", "rest"}}},
      {"cylindrical start-up + cessation (dense law, from rest, R_o = 3)", "cylindrical", dense,
       {{"Boundary/Protocol", "cessation"}, {"Boundary/Initial state", "rest"}, {"Geometry/Outer radius", "3"}}},
      {"planar reversal (dense law, from steady)", "planar", dense,
       {{"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"}}},
      {"cylindrical start-up + reversal (dense law, from rest, R_o = 3)", "cylindrical", dense,
       {{"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "rest"}, {"Geometry/Outer radius", "3"}}},
  };
  for (std::size_t number = 1; number <= scenes.size(); ++number) {
    if (only.find(char('0' + number)) == std::string::npos) continue;
    const Scene& scene = scenes[number - 1];
    const std::string type = scene.type;
    Overrides base = common;
    for (const auto* o : {&scene.material, &scene.boundary})
      for (const auto& [k, v] : *o) base[k] = v;
    base["Geometry/Type"] = type;
    auto graded = [&](int degree, int cells, double dt) {
      Overrides o = base;
      o["Discretization/Degree"] = std::to_string(degree);
      o["Discretization/Cells"] = std::to_string(cells);
      o["Discretization/Refinement"] = "graded";
      o["Discretization/Grading"] = "4";
      o["Discretization/Time step"] = num(dt);
      return o;
    };
    // cells 0: the mesh from the tolerance (fem::mesh_for_tolerance; it replaces the grading)
    auto controlled = [&](int cells, double tol) {
      Overrides o = graded(3, cells, 0.125);
      o["Discretization/Tolerance"] = num(tol);
      return o;
    };
    const bool jeffreys_scene = scene.material.at("Material/Coefficient law") == "constant";
    if (newton_only) {
      if (jeffreys_scene) newton_matrix_line(type, graded(2, 20, 0.005), 7);
      continue;
    }
    // Reference: controlled, the mesh from the tolerance, at ref_tol and 4 ref_tol (each on the
    // mesh of its tolerance), extrapolated (space and time error both ~ the tolerance):
    // s_ref = s + (s - s_4) / 3. Checks: how far the extrapolation moves it, and the run at
    // 4 ref_tol on the reference's mesh against the one on the mesh of 4 ref_tol (the same time
    // error: their difference is the space error of the coarser mesh, an upper bound of the
    // reference's).
    const double ref_tol = quick ? 1e-6 : 1e-7;
    const Run fine = run(controlled(0, ref_tol)), loose = run(controlled(0, 4 * ref_tol)),
              finer_mesh = run(controlled(0, 4 * ref_tol), 1, false, ref_tol);
    Run ref = fine;
    for (std::size_t i = 0; i < ref.s.size(); ++i) {
      ref.s[i] = fine.s[i] + (fine.s[i] - loose.s[i]) / 3;
      ref.fixed[i] = fine.fixed[i] + (fine.fixed[i] - loose.fixed[i]) / 3;
    }
    auto layer = [](const Run& r) { return r.wall_layer ? "with the wall layer" : "no wall layer"; };
    std::printf("\n== %s: wall layer %s (fem::needs_wall_layer); reference Q3, %d cells (%s), Tolerance %g and %g "
                "extrapolated (%.1f s CPU, %ld steps); the extrapolation moves it by %.1e; at %g, %d cells "
                "differ from %d by %.1e\n",
                scene.name.c_str(), fine.wall_layer ? "needed" : "not needed", fine.cells, layer(fine), ref_tol,
                4 * ref_tol, fine.seconds + loose.seconds, fine.steps, error(fine, ref), 4 * ref_tol, finer_mesh.cells,
                loose.cells, error(finer_mesh, loose));
    std::vector<benchmarks::Point> ctl, red, plain;
    std::printf("%-10s %-30s %11s %9s %7s %9s %9s %9s\n", "path", "resolution", "rel. error", "seconds", "steps",
                "rejected", "err/tol", "est/err");
    const std::vector<double> tols = quick ? std::vector<double>{1e-2, 1e-3, 1e-4}
                                           : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    for (const double tol : tols) {
      if (tol < 5 * ref_tol) continue;  // not measurable against this reference
      const Run r = run(controlled(0, tol), repeats);
      const double e = error(r, ref);
      ctl.push_back({e, r.seconds});
      char label[64];
      std::snprintf(label, sizeof label, "Tol %.0e, Q3, %d%s", tol, r.cells, r.wall_layer ? ", layer" : "");
      // err/tol: the error relative to the peak wall stress (the tolerance's unit is the steady one).
      std::printf("%-10s %-30s %11.3e %9.3f %7ld %9ld %9.2f %9.2f\n", "controlled", label, e, r.seconds, r.steps,
                  r.rejected, e / tol, r.estimate / peak(ref) / error(r, ref, true));
    }
    // The criterion's check: the same runs with the layer the other way (one repeat).
    for (const double tol : {1e-2, 1e-3, 1e-4}) {
      const Run r = run(controlled(0, tol), 1, false, 0,
                        fine.wall_layer ? fem::WallLayer::never : fem::WallLayer::always);
      const double e = error(r, ref);
      char label[64];
      std::snprintf(label, sizeof label, "Tol %.0e, Q3, %d%s", tol, r.cells, r.wall_layer ? ", layer" : "");
      std::printf("%-10s %-30s %11.3e %9.3f %7ld %9ld %9.2f %9.2f\n", r.wall_layer ? "layer on" : "layer off",
                  label, e, r.seconds, r.steps, r.rejected, e / tol, r.estimate / peak(ref) / error(r, ref, true));
    }
    const std::vector<double> dts = quick ? std::vector<double>{0.04, 0.02, 0.01}
                                          : std::vector<double>{0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125};
    Run finest, finest_half;
    for (std::size_t l = 0; l < dts.size(); ++l) {
      const double dt = dts[l];
      const int cells = int(std::lround(8 * std::pow(2.0, 2.0 * l / 3.0)));
      const Run r = run(graded(2, cells, dt), repeats);
      red.push_back({error(r, ref), r.seconds});
      char label[64];
      std::snprintf(label, sizeof label, "Q2, %d graded, dt %g", cells, dt);
      std::printf("%-10s %-30s %11.3e %9.3f %7ld\n", "reduced", label, red.back().error, r.seconds, r.steps);
      if (l + 1 == dts.size()) {
        finest = r;
        finest_half = run(graded(2, cells, dt / 2));
      }
    }
    const int levels = quick ? 3 : 6;
    for (int l = 0; l < levels; ++l) {
      const int cells = 8 << l;
      const double dt = 0.04 / (1 << l);
      Overrides o = base;
      o["Discretization/Degree"] = "1";
      o["Discretization/Cells"] = std::to_string(cells);
      o["Discretization/Time step"] = num(dt);
      const Run r = run(o, repeats);
      plain.push_back({error(r, ref), r.seconds});
      char label[64];
      std::snprintf(label, sizeof label, "Q1, %d uniform, dt %g", cells, dt);
      std::printf("%-10s %-30s %11.3e %9.3f %7ld\n", "plain", label, plain.back().error, r.seconds, r.steps);
    }
    std::printf("reference check: the finest reduced run Richardson-extrapolated in time (dt, dt/2) differs from "
                "the reference by %.1e (its space error)\n",
                error(richardson(finest, finest_half), ref));
    for (const double target : {1e-3, 1e-4}) {
      const double tc = time_at(ctl, target), tr = time_at(red, target), tp = time_at(plain, target);
      std::printf("at relative error %.0e: controlled %.3f s, reduced %.3f s, plain %.3f s; reduced/controlled %.1f, "
                  "plain/controlled %.1f\n",
                  target, tc, tr, tp, tr / tc, tp / tc);
    }
    if (jeffreys_scene) newton_matrix_line(type, graded(2, 20, 0.005), quick ? 3 : 7);
  }
  return 0;
}

// Work-precision of the Couette solvers on the planar and cylindrical reversal scenes: the
// error of the wall stress against a converged reference versus run time, for
//   reduced: the path the solver is built for (Q2, second order in time, mesh graded toward
//            the moving wall; cells grow like dt^(-2/3) so the O(h^3) space error follows
//            the O(dt^2) time error),
//   plain:   uniform Q1 refinement of mesh and step together (h and dt halved each level),
// and the ratio of their run times at equal error (log-log interpolation).
// Scenes: co-rotational Jeffreys (c1 = -0.5, c2 = 2, c3 = 0.1, c4 = 0.2, tau = 1), rho = 1,
// steady at U = 1 for t < 1, -U after; end 3. Error: max over t = 0.125 k (t > 0) of
// |s - s_ref| / max |s_ref| at the moving wall. The reference is the reduced path with 96
// cells at a quarter of the smallest step of the ladder; its own time error is estimated by
// Richardson (second order: |ref - ref(2 dt)| / 3), its space error by the change from 64
// cells; both are printed.
//
// Build: cmake --build build --target fem_work_precision; run: build/fem_work_precision [--quick | --newton]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "constitutive/model.h"
#include "fem/couette.h"

using namespace grainflow;
using Overrides = std::map<std::string, std::string>;

namespace {

struct Run {
  std::vector<double> t, s;
  double seconds = 0;
  long newton_iterations = 0, stress_updates = 0;
};

Run run(const Overrides& o, bool difference_tangent = false) {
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
  const auto model = constitutive::create_model(sec["Material"]);
  const auto r = fem::run_couette(settings, *model);
  Run out;
  out.seconds = r.stats.run_seconds;
  out.newton_iterations = r.stats.newton_iterations;
  out.stress_updates = r.stats.stress_updates;
  for (const auto& w : r.wall)
    if (w.t > 0 && std::abs(w.t / 0.125 - std::round(w.t / 0.125)) < 1e-9) {
      out.t.push_back(w.t);
      out.s.push_back(fem::CouetteResult::moving(w, settings.geometry.type));
    }
  return out;
}

double error(const Run& a, const Run& ref) {
  double e = 0, scale = 0;
  for (std::size_t i = 0; i < ref.t.size(); ++i) scale = std::max(scale, std::abs(ref.s[i]));
  for (std::size_t i = 0; i < a.t.size(); ++i)
    for (std::size_t j = 0; j < ref.t.size(); ++j)
      if (std::abs(a.t[i] - ref.t[j]) < 1e-9) e = std::max(e, std::abs(a.s[i] - ref.s[j]));
  return e / scale;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

struct Point {
  double error, seconds;
  std::string label;
};

// Run time at `target` error by log-log interpolation along a ladder (NaN outside it).
double time_at(const std::vector<Point>& ladder, double target) {
  for (std::size_t i = 0; i + 1 < ladder.size(); ++i) {
    const auto &a = ladder[i], &b = ladder[i + 1];
    if ((a.error - target) * (b.error - target) <= 0 && a.error != b.error) {
      const double f = std::log(target / a.error) / std::log(b.error / a.error);
      return std::exp(std::log(a.seconds) + f * std::log(b.seconds / a.seconds));
    }
  }
  return NAN;
}

// The Newton matrix: the consistent tangent the integration step returns with the stress
// against one extra stress update per point (the one-sided difference in gamma_dot), on one
// rung of the reduced ladder, alternating, medians of the repeats.
void newton_matrix_line(const std::string& type, const Overrides& o, int repeats) {
  std::vector<double> ta, td;
  Run a, d;
  for (int k = 0; k < repeats; ++k) {
    a = run(o);
    d = run(o, true);
    ta.push_back(a.seconds);
    td.push_back(d.seconds);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("%s Newton matrix (Q2, 20 graded, dt 0.005, median of %d): analytic tangent %.3f s, %ld Newton "
              "iterations, %ld stress updates; one extra update %.3f s, %ld iterations, %ld updates; ratio %.2f; "
              "wall stresses differ by %.1e\n",
              type.c_str(), repeats, median(ta), a.newton_iterations, a.stress_updates, median(td), d.newton_iterations,
              d.stress_updates, median(td) / median(ta), error(a, d));
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool newton_only = argc > 1 && std::strcmp(argv[1], "--newton") == 0;  // only the Newton-matrix line
  const Overrides material = {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"},
                              {"Material/c2", "2"}, {"Material/c3", "0.1"}, {"Material/c4", "0.2"},
                              {"Material/tau_p", "1"}, {"Material/tau_f", "inf"}, {"Material/Density", "1"},
                              {"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"},
                              {"Boundary/Switch time", "1"}, {"Boundary/End time", "3"},
                              {"Output/Interval", "0.125"}, {"Output/VTU", "false"}};
  for (const std::string type : {"planar", "cylindrical"}) {
    Overrides base = material;
    base["Geometry/Type"] = type;
    auto reduced = [&](double dt, int cells) {
      Overrides o = base;
      o["Discretization/Degree"] = "2";
      o["Discretization/Cells"] = std::to_string(cells);
      o["Discretization/Refinement"] = "graded";
      o["Discretization/Grading"] = "4";
      o["Discretization/Time step"] = num(dt);
      return o;
    };
    if (newton_only) {
      newton_matrix_line(type, reduced(0.005, 20), 7);
      continue;
    }
    const std::vector<double> dts = quick ? std::vector<double>{0.04, 0.02, 0.01}
                                          : std::vector<double>{0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125};
    const double dt_ref = dts.back() / 4;
    const Run ref = run(reduced(dt_ref, 96)), ref2 = run(reduced(2 * dt_ref, 96)), ref3 = run(reduced(dt_ref, 64));
    std::printf("\n== %s reversal: reference Q2, 96 graded cells, dt = %g (%.2f s); its time error %.1e, space "
                "error < %.1e\n",
                type.c_str(), dt_ref, ref.seconds, error(ref2, ref) / 3, error(ref3, ref));
    std::vector<Point> red, plain;
    std::printf("%-10s %-28s %12s %10s\n", "path", "resolution", "rel. error", "seconds");
    for (std::size_t l = 0; l < dts.size(); ++l) {
      const double dt = dts[l];
      const int cells = int(std::lround(8 * std::pow(2.0, 2.0 * l / 3.0)));
      const Run r = run(reduced(dt, cells));
      red.push_back({error(r, ref), r.seconds, "Q2, " + std::to_string(cells) + " graded, dt " + num(dt)});
      std::printf("%-10s %-28s %12.3e %10.3f\n", "reduced", red.back().label.c_str(), red.back().error, r.seconds);
    }
    const int levels = quick ? 3 : 6;
    for (int l = 0; l < levels; ++l) {
      const int cells = 8 << l;
      const double dt = 0.04 / (1 << l);
      Overrides o = base;
      o["Discretization/Degree"] = "1";
      o["Discretization/Cells"] = std::to_string(cells);
      o["Discretization/Time step"] = num(dt);
      const Run r = run(o);
      plain.push_back({error(r, ref), r.seconds, "Q1, " + std::to_string(cells) + " uniform, dt " + num(dt)});
      std::printf("%-10s %-28s %12.3e %10.3f\n", "plain", plain.back().label.c_str(), plain.back().error, r.seconds);
    }
    for (const double target : {1e-3, 1e-4}) {
      const double tr = time_at(red, target), tp = time_at(plain, target);
      std::printf("at relative error %.0e: reduced %.3f s, plain %.3f s, ratio plain/reduced %.1f\n", target, tr, tp,
                  tp / tr);
    }
    newton_matrix_line(type, reduced(0.005, 20), quick ? 3 : 7);
  }
  return 0;
}

// Shared pieces of the material-point work-precision benchmarks: the error of a run against
// a reference, a timed measurement, and the run time at a target error along a curve.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/io.h"
#include "constitutive/point_driver/point_driver.h"

namespace grainflow::benchmarks {

struct Point {
  double error, seconds;
};

/// max_t |sigma - sigma_ref| / max_t |sigma_ref| over the common samples.
inline double max_error(const constitutive::PointRun& a, const constitutive::PointRun& ref) {
  double e = 0, s = 0;
  for (std::size_t i = 0; i < std::min(a.samples.size(), ref.samples.size()); ++i) {
    e = std::max(e, (a.samples[i].sigma - ref.samples[i].sigma).norm());
    s = std::max(s, ref.samples[i].sigma.norm());
  }
  return e / s;
}

/// Error and mean run time, repeating the run until 0.2 s have passed (short runs timed reliably).
inline Point measure(const constitutive::Model& m, const constitutive::LoadingPath& path, constitutive::InitialState init,
                     const constitutive::IntegrationSettings& s, const constitutive::PointRun& ref) {
  int reps = 0;
  constitutive::PointRun run;
  const double t0 = wall_seconds();
  do {
    run = constitutive::run_point(m, path, init, 0.6, s, 0.1);
    ++reps;
  } while (wall_seconds() - t0 < 0.2);
  return {max_error(run, ref), (wall_seconds() - t0) / reps};
}

/// Run time at error `target` by log-log interpolation along a curve; where the curve does not
/// bracket the target, the cheapest point that meets it (NaN if none does).
inline double time_at(std::vector<Point> c, double target) {
  std::sort(c.begin(), c.end(), [](const Point& a, const Point& b) { return a.error > b.error; });
  for (std::size_t i = 0; i + 1 < c.size(); ++i)
    if (c[i].error >= target && c[i + 1].error <= target) {
      const double u = std::log(target / c[i].error) / std::log(c[i + 1].error / c[i].error);
      return std::exp(std::log(c[i].seconds) + u * std::log(c[i + 1].seconds / c[i].seconds));
    }
  double best = NAN;
  for (const auto& p : c)
    if (p.error <= target) best = std::isnan(best) ? p.seconds : std::min(best, p.seconds);
  return best;
}

/// One method's curve: a run per setting (time step, or the relative tolerance for cvode),
/// each printed as a table row.
inline std::vector<Point> sweep(const constitutive::Model& m, const constitutive::LoadingPath& path,
                                constitutive::InitialState init, const std::string& method,
                                const std::vector<double>& settings, const constitutive::PointRun& ref) {
  std::vector<Point> curve;
  for (double v : settings) {
    constitutive::IntegrationSettings s;
    s.method = method;
    s.time_step = method == "cvode" ? 1e-2 : v;
    s.tolerance = method == "cvode" ? v : 1e-8;
    const Point pt = measure(m, path, init, s, ref);
    curve.push_back(pt);
    std::printf("%-10s %-12.3g %-12.3e %-12.3e\n", method.c_str(), v, pt.error, pt.seconds);
  }
  return curve;
}

/// The ratio lines: run time of `reference` over each method's, at error `target`.
inline void print_ratios(const std::vector<std::pair<std::string, std::vector<Point>>>& curves,
                         const std::string& reference, double target, int digits) {
  double t_ref = NAN;
  for (const auto& [m, c] : curves)
    if (m == reference) t_ref = time_at(c, target);
  for (const auto& [m, c] : curves) {
    const double t = time_at(c, target);
    std::printf("ratio  %-8s run time at error %.0e: %.3e s, CVODE/%s = %.*f\n", m.c_str(), target, t, m.c_str(),
                digits, t_ref / t);
  }
}

}  // namespace grainflow::benchmarks

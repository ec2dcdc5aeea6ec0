#include "constitutive/point_driver/point_driver.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/io.h"

namespace grainflow::constitutive {

PointRun run_point(const Model& model, const LoadingPath& path, InitialState initial, double phi0,
                   const IntegrationSettings& settings, double output_interval) {
  if (!(output_interval > 0)) throw InputError("Output/Interval must be positive");
  const double t_start = wall_seconds();
  PointRun run;
  State y;
  Mat3 L_prev;
  if (initial == InitialState::rest) {
    y = model.rest_state(phi0);
    L_prev = Mat3::Zero();
  } else {
    L_prev = path.L_before(0.0);
    y = model.steady_state(L_prev, phi0);
  }
  auto integrator = create_integrator(settings, model, path);
  // Reserve what is expected, at most 65536 samples: the vector grows with what is written
  // (Output/Interval = 1e-12 must not reserve 1e13 samples; the run's budget is checked
  // before, docs/reliability.md).
  const double expected_samples = path.end_time() / output_interval + 8;
  run.samples.reserve(expected_samples < 65536 ? std::size_t(expected_samples) : 65536);
  auto sample = [&](double t, const Mat3& L) { run.samples.push_back({t, L, model.stress(y, L), y}); };

  sample(0.0, L_prev);
  if (path.L(0.0) != L_prev) {
    model.jump(y, L_prev, path.L(0.0));
    sample(0.0, path.L(0.0));
  }

  // Events: output times, jumps and breakpoints of the path, merged; every one is a step
  // boundary, and the stress is sampled at output times and on both sides of every jump.
  enum Flag { kOutput = 1, kJump = 2, kBreak = 4 };
  const double end = path.end_time();
  const double tiny = 1e-12 * std::max(1.0, end);
  std::vector<std::pair<double, int>> events;
  const long n_out = long(std::floor(end / output_interval + 1e-9));
  for (long k = 1; k <= n_out; ++k) events.push_back({k * output_interval, kOutput});
  events.push_back({end, kOutput});
  for (double b : path.breakpoints()) events.push_back({b, kBreak});
  for (double j : path.jumps()) events.push_back({j, kJump});
  std::sort(events.begin(), events.end());
  std::vector<std::pair<double, int>> merged;
  for (const auto& e : events) {
    if (!merged.empty() && std::abs(e.first - merged.back().first) <= tiny)
      merged.back().second |= e.second;
    else
      merged.push_back(e);
  }

  double t = 0.0;
  for (const auto& [te, flags] : merged) {
    if (te <= t || te > end + tiny) continue;
    integrator->advance(model, y, t, te, path);
    if (!y.allFinite()) {
      std::ostringstream where;
      where << "at t = " << te << " (model " << model.name() << ", method " << integrator->name()
            << "; samples up to t = " << run.samples.back().t << " are kept)";
      check_finite(y, where.str());
    }
    t = te;
    if (flags & kJump) {
      const Mat3 Lb = path.L_before(te), La = path.L(te);
      sample(te, Lb);
      model.jump(y, Lb, La);
      integrator->reset();
      sample(te, La);
    } else if (flags & kOutput) {
      sample(te, path.L_before(te));
    }
  }
  run.stats = integrator->stats();
  run.run_seconds = wall_seconds() - t_start;
  return run;
}

ProtocolSummary summarize(const std::vector<PointSample>& s, const ShearProtocol& p) {
  ProtocolSummary out;
  if (s.empty()) return out;
  auto pressure = [](const Mat3& m) { return -m.trace() / 3.0; };
  out.final_sxy = s.back().sigma(0, 1);
  if (!has_switch(p)) {
    out.steady_sxy = s.back().sigma(0, 1);
    out.steady_syy = s.back().sigma(1, 1);
    out.steady_pressure = pressure(s.back().sigma);
    return out;
  }
  std::size_t before = s.size();
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i].t == p.switch_time && s[i + 1].t == p.switch_time) {
      before = i;
      break;
    }
  if (before == s.size()) return out;
  const double s0 = s[before].sigma(0, 1);
  out.steady_sxy = s0;
  out.steady_syy = s[before].sigma(1, 1);
  out.steady_pressure = pressure(s[before].sigma);
  out.jump_sxy = s[before + 1].sigma(0, 1) - s0;
  if (p.kind == "cessation") {
    out.residual_fraction = s0 != 0 ? out.final_sxy / s0 : NAN;
  } else if (p.kind == "rotation") {
    // The shear stress along the new direction x' = cos theta e_x + sin theta e_z; it changes
    // sign after the turn only if the turn exceeds 90 degrees.
    double c = 1, sn = 0;
    direction_of(p.rotation_angle, c, sn);
    auto along = [&](const Mat3& m) { return c * m(0, 1) + sn * m(2, 1); };
    const double a0 = along(s[before].sigma);
    for (std::size_t i = before + 1; c < 0 && i < s.size(); ++i) {
      const double v = along(s[i].sigma);
      if (v * a0 <= 0) {
        double tc = s[i].t;
        if (i > before + 1) {
          const double u = along(s[i - 1].sigma);
          tc = s[i - 1].t + (s[i].t - s[i - 1].t) * u / (u - v);
        }
        out.strain_to_zero_crossing = std::abs(p.shear_rate) * (tc - p.switch_time);
        break;
      }
    }
  } else if (p.kind == "reversal") {
    for (std::size_t i = before + 1; i < s.size(); ++i) {
      const double v = s[i].sigma(0, 1);
      if (v * s0 <= 0) {
        double tc = s[i].t;
        if (i > before + 1) {
          const double u = s[i - 1].sigma(0, 1);
          tc = s[i - 1].t + (s[i].t - s[i - 1].t) * u / (u - v);
        }
        out.strain_to_zero_crossing = std::abs(p.shear_rate) * (tc - p.switch_time);
        break;
      }
    }
  }
  return out;
}

}  // namespace grainflow::constitutive

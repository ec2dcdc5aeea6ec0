#include "calibration/model_series.h"

#include <algorithm>
#include <cmath>

#include "constitutive/coefficient_laws/table.h"
#include "constitutive/point_driver/point_driver.h"
#include "constitutive/zhang_rauenzahn.h"

namespace grainflow::calibration {

using namespace constitutive;

ProtocolSpec protocol_of(const DemRun& run) {
  ProtocolSpec p;
  p.kind = run.protocol.kind;
  p.shear_rate = run.protocol.shear_rate;
  p.switch_time = run.protocol.switch_time;
  p.t0 = run.stress.t.front();
  p.end_time = run.stress.t.back();
  p.rotation_angle = run.protocol.rotation_angle;
  p.rate_factor = run.protocol.rate_factor;
  p.steady_start = run.summary.initial_state == "steady";
  start_before_switch(p);
  return p;
}

void start_before_switch(ProtocolSpec& p) {
  // The path's jumps lie in (0, end]: the law's steady state an instant before the switch.
  if (p.steady_start && std::isfinite(p.switch_time) && p.switch_time <= p.t0)
    p.t0 = p.switch_time - 1e-9 * std::max(1.0, std::abs(p.end_time - p.switch_time));
}

ShearHistory point_history(const ProtocolSpec& p) {
  ShearHistory h;
  h.kind = p.kind;
  h.shear_rate = p.shear_rate;
  h.end_time = p.end_time - p.t0;
  h.switch_time = std::isfinite(p.switch_time) ? p.switch_time - p.t0 : h.end_time;
  h.rotation_angle = p.rotation_angle;
  h.rate_factor = p.rate_factor;
  return h;
}

std::unique_ptr<Model> table_model(const ParametersFile& file, bool extrapolate) {
  return std::make_unique<ZhangRauenzahn>(std::make_unique<TableLaw>(file, extrapolate, "calibration table"));
}

std::unique_ptr<Model> point_model(const CalibrationPoint& point, double gamma_min) {
  ParametersFile f;
  f.gamma_min = gamma_min;
  f.points = {point};
  return table_model(f, true);
}

std::vector<Vec6> model_series(const Model& model, const ProtocolSpec& p, double phi, const std::vector<double>& t,
                               std::size_t switch_index) {
  const ShearProtocol sp = point_history(p);
  const auto path = make_shear_path(sp);
  // Sample at least as finely as the DEM output.
  double dt = sp.end_time;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) dt = std::min(dt, t[i] - t[i - 1]);
  IntegrationSettings settings;
  settings.method = "auto";
  settings.time_step = std::min(1e-2 * sp.end_time, dt);
  const PointRun run = run_point(model, *path, p.steady_start ? InitialState::steady : InitialState::rest, phi, settings, dt);
  const auto& s = run.samples;
  // Split at the switch: the sample pair with equal t there.
  std::size_t cut = s.size();
  for (std::size_t i = 1; i + 1 < s.size(); ++i)
    if (s[i].t == s[i + 1].t && s[i].t > 0) {
      cut = i + 1;
      break;
    }
  auto interpolate = [&](std::size_t a, std::size_t b, double tt) {
    // s[a, b) sorted by t; clamp outside.
    if (tt <= s[a].t) return to_voigt(s[a].sigma);
    if (tt >= s[b - 1].t) return to_voigt(s[b - 1].sigma);
    std::size_t lo = a, hi = b - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (s[mid].t <= tt ? lo : hi) = mid;
    }
    const double w = (tt - s[lo].t) / (s[hi].t - s[lo].t);
    return Vec6((1 - w) * to_voigt(s[lo].sigma) + w * to_voigt(s[hi].sigma));
  };
  // Skip the t = 0 rest sample (pre-start-up jump) so that t = 0 is the state after start-up.
  std::size_t first = (s.size() > 1 && s[1].t == 0) ? 1 : 0;
  std::vector<Vec6> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tt = t[i] - p.t0;
    out[i] = (i >= switch_index && cut < s.size()) ? interpolate(cut, s.size(), tt) : interpolate(first, std::min(cut, s.size()), tt);
  }
  return out;
}

}  // namespace grainflow::calibration

#include "calibration/validation.h"

#include <algorithm>
#include <cmath>

#include "calibration/model_series.h"
#include "common/shear_history.h"

namespace grainflow::calibration {

/// Centered running mean of x over `width` samples, not mixing samples across index k0.
std::vector<double> running_mean(const std::vector<double>& x, std::size_t k0, int width) {
  std::vector<double> out(x.size());
  const long h = width / 2, n = long(x.size());
  for (long i = 0; i < n; ++i) {
    const long lo = i < long(k0) ? 0 : long(k0), hi = i < long(k0) ? long(k0) : n;
    double s = 0;
    int c = 0;
    for (long j = std::max(lo, i - h); j < std::min(hi, i + h + 1); ++j) s += x[j], ++c;
    out[i] = s / c;
  }
  return out;
}

ProtocolMetrics protocol_metrics(const std::vector<double>& t, const std::vector<double>& sxy,
                                 const std::vector<double>& p, std::size_t k0, double ts, double g,
                                 const std::string& kind) {
  ProtocolMetrics m;
  const std::size_t n = t.size();
  if (k0 == 0 || k0 >= n) return m;
  const double t_start = t.front(), span = ts - t_start;
  double s = 0, q = 0;
  int c = 0;
  for (std::size_t i = 0; i < k0; ++i)
    if (t[i] >= ts - 0.5 * span) s += sxy[i], q += p[i], ++c;
  if (c == 0) s = sxy[k0 - 1], q = p[k0 - 1], c = 1;
  m.steady_sxy = s / c;
  m.steady_pressure = q / c;
  m.jump_sxy = sxy[k0] - m.steady_sxy;
  m.jump_fraction = m.jump_sxy / m.steady_sxy;
  if (kind == "reversal")
    for (std::size_t i = k0; i < n; ++i)
      if (sxy[i] * m.steady_sxy <= 0) {
        double tc = t[i];
        if (i > k0) tc = t[i - 1] + (t[i] - t[i - 1]) * sxy[i - 1] / (sxy[i - 1] - sxy[i]);
        m.zero_crossing_strain = std::abs(g) * (tc - ts);
        break;
      }
  if (kind == "reversal") {
    const std::vector<double> ss = running_mean(sxy, k0, 5);
    for (std::size_t i = k0; i < n; ++i)
      if (ss[i] * m.steady_sxy <= -0.5 * m.steady_sxy * m.steady_sxy) {
        m.half_rebuild_strain = std::abs(g) * (t[i] - ts);
        break;
      }
  }
  if (kind == "cessation") {
    const std::size_t tail = std::max<std::size_t>(1, (n - k0) / 10);
    double e = 0;
    for (std::size_t i = n - tail; i < n; ++i) e += sxy[i] / tail;
    m.residual_fraction = e / m.steady_sxy;
  }
  // Lowest pressure after the switch, of a 5-sample running mean (noise would bias a raw minimum).
  const std::vector<double> ps = running_mean(p, k0, 5);
  std::size_t imin = k0;
  for (std::size_t i = k0; i < n; ++i)
    if (ps[i] < ps[imin]) imin = i;
  m.pressure_min_fraction = ps[imin] / m.steady_pressure;
  m.pressure_min_strain = std::abs(g) * (t[imin] - ts);
  return m;
}

Validation validate(const DemRun& run, const constitutive::Model& model, StressPart part, const std::string& mode,
                    bool held_out) {
  Validation v;
  v.run = run.dir;
  v.mode = mode;
  v.kind = run.protocol.kind;
  v.held_out = held_out;
  v.phi = run.summary.volume_fraction;
  v.gamma_dot = std::abs(run.protocol.shear_rate);
  const auto& s = run.stress;
  const std::size_t n = s.size(), k0 = run.protocol.switch_index;
  v.t = s.t;
  v.Z = s.Z;
  v.dem_stress.resize(n);
  for (std::size_t i = 0; i < n; ++i) v.dem_stress[i] = s.stress(i, part);
  v.model_stress = model_series(model, protocol_of(run), v.phi, s.t, k0);
  std::vector<double> ds(n), dp(n), ms(n), mp(n);
  for (std::size_t i = 0; i < n; ++i) {
    ds[i] = v.dem_stress[i][3];
    ms[i] = v.model_stress[i][3];
    dp[i] = -(v.dem_stress[i][0] + v.dem_stress[i][1] + v.dem_stress[i][2]) / 3;
    mp[i] = -(v.model_stress[i][0] + v.model_stress[i][1] + v.model_stress[i][2]) / 3;
  }
  const std::size_t from = k0 < n ? k0 : 0;
  // Normalised by the RMS of the DEM in the steady second half before the switch: after a
  // cessation the DEM stress may vanish, and RMS(DEM) after the switch would be no scale.
  const std::size_t ref_begin = from > 4 ? from / 2 : 0, ref_end = from > 4 ? from : n;
  auto nrms = [&](auto get) {
    double e = 0, r = 0;
    for (std::size_t i = from; i < n; ++i) {
      const double d = get(v.dem_stress[i]), m = get(v.model_stress[i]);
      e += (m - d) * (m - d);
    }
    for (std::size_t i = ref_begin; i < ref_end; ++i) r += std::pow(get(v.dem_stress[i]), 2);
    return r > 0 ? std::sqrt(e / double(n - from) / (r / double(ref_end - ref_begin))) : NAN;
  };
  v.nrms_sxy = nrms([](const Vec6& x) { return x[3]; });
  v.nrms_syy = nrms([](const Vec6& x) { return x[1]; });
  v.nrms_pressure = nrms([](const Vec6& x) { return -(x[0] + x[1] + x[2]) / 3; });
  // Noise floor: the NRMS a model equal to the DEM mean would score in the steady second
  // half before the switch (DEM fluctuations alone).
  if (k0 > 4 && k0 <= n) {
    auto floor = [&](auto get) {
      const std::size_t a = k0 / 2;
      double mean = 0;
      for (std::size_t i = a; i < k0; ++i) mean += get(v.dem_stress[i]) / double(k0 - a);
      double e = 0, r = 0;
      for (std::size_t i = a; i < k0; ++i) {
        const double d = get(v.dem_stress[i]);
        e += (d - mean) * (d - mean);
        r += d * d;
      }
      return r > 0 ? std::sqrt(e / r) : NAN;
    };
    v.floor_sxy = floor([](const Vec6& x) { return x[3]; });
    v.floor_syy = floor([](const Vec6& x) { return x[1]; });
    v.floor_pressure = floor([](const Vec6& x) { return -(x[0] + x[1] + x[2]) / 3; });
  }
  std::string metric_kind = v.kind;
  if (v.kind == "rotation") {
    // The shear stress along the new direction x' = cos theta e_x + sin theta e_z,
    // sigma_x'y = cos theta sigma_xy + sin theta sigma_zy: past 90 degrees it changes sign as
    // after a reversal, and the reversal's numbers apply to it.
    double c, sn;
    direction_of(run.protocol.rotation_angle, c, sn);
    for (std::size_t i = 0; i < n; ++i) {
      ds[i] = c * v.dem_stress[i][3] + sn * v.dem_stress[i][5];
      ms[i] = c * v.model_stress[i][3] + sn * v.model_stress[i][5];
    }
    if (c < 0) metric_kind = "reversal";
  }
  const double ts = run.protocol.switch_time, g = run.protocol.shear_rate;
  v.dem = protocol_metrics(s.t, ds, dp, k0, ts, g, metric_kind);
  v.model = protocol_metrics(s.t, ms, mp, k0, ts, g, metric_kind);
  if (k0 > 0 && k0 < n) {
    double z = 0;
    int c = 0;
    for (std::size_t i = 0; i < k0; ++i)
      if (s.t[i] >= ts - 0.05 * (ts - s.t.front())) z += s.Z[i], ++c;
    v.Z_steady = c ? z / c : s.Z[k0 - 1];
    const std::vector<double> zs = running_mean(s.Z, k0, 5);
    std::size_t imin = k0;
    for (std::size_t i = k0; i < n; ++i)
      if (zs[i] < zs[imin]) imin = i;
    v.Z_min_fraction = zs[imin] / v.Z_steady;
    v.Z_min_strain = std::abs(g) * (s.t[imin] - ts);
  }
  return v;
}

}  // namespace grainflow::calibration

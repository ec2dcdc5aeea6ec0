#include "calibration/steady_window.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/parameters.h"

namespace grainflow::calibration {

std::size_t mser_truncation(const std::vector<double>& x) {
  // Batch means of 5 samples, then d* = argmin_d sum_{j>=d} (b_j - mean_d)^2 / (m - d)^2.
  const std::size_t batch = 5, m = x.size() / batch;
  if (m < 4) return 0;
  std::vector<double> b(m);
  for (std::size_t j = 0; j < m; ++j) {
    double s = 0;
    for (std::size_t i = 0; i < batch; ++i) s += x[j * batch + i];
    b[j] = s / batch;
  }
  // Suffix sums give every candidate in O(m).
  std::vector<double> s1(m + 1, 0.0), s2(m + 1, 0.0);
  for (std::size_t j = m; j-- > 0;) {
    s1[j] = s1[j + 1] + b[j];
    s2[j] = s2[j + 1] + b[j] * b[j];
  }
  std::size_t best = 0;
  double best_v = INFINITY;
  for (std::size_t d = 0; d <= m / 2; ++d) {
    const double k = double(m - d);
    const double v = (s2[d] - s1[d] * s1[d] / k) / (k * k);
    if (v < best_v) {
      best_v = v;
      best = d;
    }
  }
  return best * batch;
}

void block_mean(const std::vector<double>& x, std::size_t begin, std::size_t end, int blocks, double& mean,
                double& se) {
  const std::size_t n = end - begin, len = n / blocks;
  if (blocks < 2 || len < 1) {
    mean = se = NAN;
    return;
  }
  std::vector<double> m(blocks, 0.0);
  for (int b = 0; b < blocks; ++b) {
    for (std::size_t i = 0; i < len; ++i) m[b] += x[begin + b * len + i];
    m[b] /= len;
  }
  mean = 0;
  for (double v : m) mean += v;
  mean /= blocks;
  double var = 0;
  for (double v : m) var += (v - mean) * (v - mean);
  se = std::sqrt(var / (blocks - 1) / blocks);
}

SteadyAverage steady_average(const StressSeries& s, StressPart part, std::size_t end_index,
                             const SteadySettings& settings, const std::string& where) {
  const std::size_t end = std::min(end_index, s.size());
  std::vector<double> sxy(end), syy(end);
  for (std::size_t i = 0; i < end; ++i) {
    const Vec6 v = s.stress(i, part);
    sxy[i] = v[3];
    syy[i] = v[1];
  }
  std::size_t begin = 0;
  if (settings.start_strain >= 0) {
    const double g = std::abs(s.gamma_dot.front());
    while (begin < end && g * (s.t[begin] - s.t.front()) < settings.start_strain) ++begin;
  } else {
    begin = std::max(mser_truncation(sxy), mser_truncation(syy));
  }
  const int B = std::max(2, settings.blocks);
  std::ostringstream msg;
  if (end < begin + 4 * std::size_t(B)) {
    msg << where << ": never reached steady state: the steady window [" << (begin < end ? s.t[begin] : s.t.back()) << ", "
        << s.t[end - 1] << "] has " << (end > begin ? end - begin : 0) << " samples, fewer than 4 per block for "
        << B << " blocks (Fit/Steady start strain = " << settings.start_strain << ", Fit/Blocks = " << B
        << "; a longer run gives more)";
    throw InputError(msg.str());
  }
  if (settings.start_strain < 0 && begin >= end / 2 - 5) {
    msg << where << ": never reached steady state: the start-up transient (MSER) fills the first half of the window "
        << "(up to t = " << s.t[begin] << "; a run longer than twice the transient, or Fit/Steady start strain >= 0, is needed)";
    throw InputError(msg.str());
  }
  SteadyAverage a;
  a.begin = begin;
  a.end = end;
  a.t_begin = s.t[begin];
  a.t_end = s.t[end - 1];
  const std::size_t n = end - begin, len = n / B;
  std::vector<Vec6> m(B, Vec6::Zero());
  for (int b = 0; b < B; ++b) {
    for (std::size_t i = 0; i < len; ++i) m[b] += s.stress(begin + b * len + i, part);
    m[b] /= double(len);
    a.mean += m[b] / B;
  }
  for (int b = 0; b < B; ++b) a.cov_mean += (m[b] - a.mean) * (m[b] - a.mean).transpose();
  a.cov_mean /= double(B - 1) * B;
  Vec6 var = Vec6::Zero();
  for (std::size_t i = begin; i < begin + B * len; ++i) {
    const Vec6 d = s.stress(i, part) - a.mean;
    var += d.cwiseProduct(d);
  }
  var /= double(B * len - 1);
  a.sample_std = var.cwiseSqrt();
  for (int k = 0; k < 6; ++k)
    a.inefficiency[k] = var[k] > 0 ? std::max(1.0, double(B * len) * a.cov_mean(k, k) / var[k]) : 1.0;
  block_mean(s.Z, begin, end, B, a.Z, a.Z_se);
  // Drift: the two halves of the window must agree.
  auto drift = [&](const std::vector<double>& x) {
    const std::size_t mid = begin + n / 2;
    double m1, e1, m2, e2;
    // As many blocks per half as the whole window has (t with 2(B-1) dof: a false alarm at
    // drift_z = 4 is below 1e-3 per component for B = 10), fewer only if blocks get too short.
    int hb = B;
    while (hb > 2 && (mid - begin) / hb < 4) --hb;
    block_mean(x, begin, mid, hb, m1, e1);
    block_mean(x, mid, end, hb, m2, e2);
    const double se = std::sqrt(e1 * e1 + e2 * e2);
    return se > 0 ? std::abs(m1 - m2) / se : (m1 == m2 ? 0.0 : INFINITY);
  };
  a.drift_z_sxy = drift(sxy);
  a.drift_z_syy = drift(syy);
  if (a.drift_z_sxy > settings.drift_z || a.drift_z_syy > settings.drift_z) {
    msg << where << ": never reached steady state in the window [" << a.t_begin << ", " << a.t_end
        << "]: the two halves of the window differ by " << std::max(a.drift_z_sxy, a.drift_z_syy)
        << " standard errors (sigma_" << (a.drift_z_sxy >= a.drift_z_syy ? "xy" : "yy") << "; Drift tolerance = "
        << settings.drift_z << ")";
    throw InputError(msg.str());
  }
  return a;
}

}  // namespace grainflow::calibration

#include "app/map/map_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibration/dem_run.h"
#include "calibration/tail_fit.h"
#include "common/csv_table.h"
#include "common/io.h"
#include "common/parameters.h"
#include "common/run_format.h"

namespace grainflow::map {

namespace {

double number(const nlohmann::json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number())
    throw InputError(where + ": no number '" + key + "' (the map needs Statistics stress, pressure, groups, ages)");
  return j[key].get<double>();
}

Measured steady(const nlohmann::json& s, const std::string& column, const std::string& where) {
  return {number(s["mean"], column, where + " steady.mean"), number(s["stderr"], column, where + " steady.stderr")};
}

/// Mean and standard error of the ended-contact lifetimes, from the histogram's bin centres
/// (the overflow bin [a_max, inf) counted at a_max: a lower bound, and contacts still alive
/// at the end of the run are not counted at all: see docs/map.md).
Measured mean_lifetime(const calibration::AgeHistogram& h) {
  double n = 0, s = 0, s2 = 0;
  for (std::size_t i = 0; i < h.ended.size(); ++i) {
    const double a = std::isfinite(h.hi[i]) ? 0.5 * (h.lo[i] + h.hi[i]) : h.lo[i];
    n += h.ended[i], s += h.ended[i] * a, s2 += h.ended[i] * a * a;
  }
  if (n < 2) return {};
  const double mean = s / n, var = std::max(0.0, s2 / n - mean * mean);
  return {mean, std::sqrt(var / n)};
}

Measured ratio(const Measured& a, const Measured& b) {
  // Errors combined as if independent (tau and p are correlated in a run: an estimate).
  const double r = a.value / b.value;
  return {r, std::abs(r) * std::hypot(a.se / a.value, b.se / b.value)};
}

}  // namespace

MapPoint read_map_point(const std::string& dir) {
  const std::string where = dir + "/" + run_format::kSummaryFile;
  const nlohmann::json j = nlohmann::json::parse(read_text_file(where));
  MapPoint p;
  p.seeds = 1;
  p.C = number(j, "volume_fraction", where);
  p.gamma_dot = std::abs(number(j, "shear_rate", where));
  p.K_star = number(j["dimensionless"], "K_star", where + " dimensionless");
  const double rho = number(j["particles"], "density", where + " particles");
  const double d = 2 * number(j["particles"], "radius", where + " particles");
  const double scale = rho * d * d * p.gamma_dot * p.gamma_dot;  // rho D^2 gamma_dot^2
  const nlohmann::json& s = j["steady"];
  p.Z = steady(s, "Z", where);
  const Measured txy = steady(s, "txy", where), pr = steady(s, "p", where);
  p.tau_star = {std::abs(txy.value) / scale, txy.se / scale};
  p.p_star = {pr.value / scale, pr.se / scale};
  p.mu_e = ratio(p.tau_star, p.p_star);
  p.sigma_xx = steady(s, "txx", where), p.sigma_yy = steady(s, "tyy", where);
  p.sigma_zz = steady(s, "tzz", where), p.sigma_xy = txy;
  p.group_max = steady(s, "group_max", where);
  const calibration::AgeHistogram h = calibration::read_ages_csv(dir + "/" + run_format::kAgesFile);
  const double t_binary = number(j, "contact_time", where);
  const Measured life = mean_lifetime(h);
  p.m_prime = {life.value / t_binary - 1, life.se / t_binary};
  try {
    const auto tail = calibration::fit_exponential_tail(h.lo, h.hi, h.live, {}, h.path + " (live ages)");
    p.tau_p_gamma_dot = {tail.tau * p.gamma_dot, tail.sigma * p.gamma_dot};
  } catch (const InputError&) {
    // No exponential tail (too few long contacts, e.g. a dilute gas): left empty.
  }
  return p;
}

MapPoint combine_seeds(const std::vector<MapPoint>& runs) {
  if (runs.size() == 1) return runs.front();
  MapPoint p = runs.front();
  p.seeds = int(runs.size());
  auto over = [&](Measured MapPoint::*q) {
    double n = 0, s = 0, s2 = 0;
    for (const auto& r : runs)
      if (std::isfinite((r.*q).value)) n += 1, s += (r.*q).value, s2 += (r.*q).value * (r.*q).value;
    Measured m;
    if (n == 0) return m;
    m.value = s / n;
    m.se = n > 1 ? std::sqrt(std::max(0.0, (s2 - n * m.value * m.value) / (n - 1)) / n) : (runs.front().*q).se;
    return m;
  };
  for (auto q : {&MapPoint::Z, &MapPoint::tau_star, &MapPoint::p_star, &MapPoint::mu_e, &MapPoint::m_prime,
                 &MapPoint::group_max, &MapPoint::tau_p_gamma_dot, &MapPoint::sigma_xx, &MapPoint::sigma_yy,
                 &MapPoint::sigma_zz, &MapPoint::sigma_xy})
    p.*q = over(q);
  return p;
}

void rate_indices(std::vector<MapPoint>& points) {
  std::map<double, std::vector<std::size_t>> rows;  // C -> points, by increasing K*
  for (std::size_t i = 0; i < points.size(); ++i) rows[points[i].C].push_back(i);
  for (auto& [c, idx] : rows) {
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return points[a].K_star < points[b].K_star; });
    for (std::size_t k = 0; k < idx.size(); ++k) {
      if (idx.size() < 2) continue;
      const MapPoint& lo = points[idx[k == 0 ? 0 : k - 1]];
      const MapPoint& hi = points[idx[k + 1 == idx.size() ? k : k + 1]];
      const double dx = std::log(hi.K_star) - std::log(lo.K_star);
      const double slope = (std::log(hi.tau_star.value) - std::log(lo.tau_star.value)) / dx;
      // se of ln tau* is se(tau*) / tau*; the two ends are independent runs.
      const double se = std::hypot(hi.tau_star.se / hi.tau_star.value, lo.tau_star.se / lo.tau_star.value) / std::abs(dx);
      points[idx[k]].rate_index = {1 - slope, se};
    }
  }
}

void write_map_table(const std::vector<MapPoint>& points, const std::string& path) {
  std::ostringstream o;
  o << "C,K_star,gamma_dot,seeds,Z,Z_se,mu_e,mu_e_se,p_star,p_star_se,tau_star,tau_star_se,rate_index,rate_index_se,"
       "m_prime,m_prime_se,group_max,group_max_se,tau_p_gamma_dot,tau_p_gamma_dot_se,sigma_xx,sigma_xx_se,sigma_yy,"
       "sigma_yy_se,sigma_zz,sigma_zz_se,sigma_xy,sigma_xy_se\n";
  o << std::setprecision(6);
  for (const auto& p : points) {
    o << p.C << "," << p.K_star << "," << p.gamma_dot << "," << p.seeds;
    for (const Measured& m : {p.Z, p.mu_e, p.p_star, p.tau_star, p.rate_index, p.m_prime, p.group_max, p.tau_p_gamma_dot})
      o << "," << m.value << "," << m.se;
    // The stress with more digits: the coefficient table is inverted from it.
    o << std::setprecision(12);
    for (const Measured& m : {p.sigma_xx, p.sigma_yy, p.sigma_zz, p.sigma_xy}) o << "," << m.value << "," << m.se;
    o << std::setprecision(6) << "\n";
  }
  write_file_atomic(path, o.str());
}

std::vector<MapPoint> read_map_table(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  std::vector<MapPoint> points(t.rows());
  auto fill = [&](const std::string& name, Measured MapPoint::*q) {
    const auto &v = t.column(name), &se = t.column(name + "_se");
    for (std::size_t i = 0; i < v.size(); ++i) points[i].*q = {v[i], se[i]};
  };
  for (std::size_t i = 0; i < t.rows(); ++i) {
    points[i].C = t.column("C")[i];
    points[i].K_star = t.column("K_star")[i];
    points[i].gamma_dot = t.column("gamma_dot")[i];
    points[i].seeds = int(t.column("seeds")[i]);
  }
  fill("Z", &MapPoint::Z), fill("mu_e", &MapPoint::mu_e), fill("p_star", &MapPoint::p_star);
  fill("tau_star", &MapPoint::tau_star), fill("rate_index", &MapPoint::rate_index);
  fill("m_prime", &MapPoint::m_prime), fill("group_max", &MapPoint::group_max);
  fill("tau_p_gamma_dot", &MapPoint::tau_p_gamma_dot), fill("sigma_xx", &MapPoint::sigma_xx);
  fill("sigma_yy", &MapPoint::sigma_yy), fill("sigma_zz", &MapPoint::sigma_zz), fill("sigma_xy", &MapPoint::sigma_xy);
  return points;
}

}  // namespace grainflow::map

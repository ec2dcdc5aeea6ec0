#include "app/map/map_interpolation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "app/map/map_coefficients.h"
#include "common/io.h"
#include "common/parameters.h"
#include "constitutive/coefficient_laws/table.h"
#include "constitutive/steady_shear.h"

namespace grainflow::map {
namespace {

/// The steady sigma_xy and p of the table law built from `grid` at (C, gamma_dot).
std::pair<double, double> table_stress(const std::vector<MapPoint>& grid, double C, double g) {
  const constitutive::TableLaw law(map_parameters(grid, "grid"), false, "the map's table");
  const constitutive::SteadyShearStress s = constitutive::steady_shear_stress(law.evaluate(C, g), g);
  return {s.sxy, -(s.sxx + s.syy + s.szz) / 3};
}

Measured pressure(const MapPoint& p) {
  const double v = -(p.sigma_xx.value + p.sigma_yy.value + p.sigma_zz.value) / 3;
  // p* = p / (rho D^2 gamma_dot^2): the same scale converts its standard error.
  return {v, p.p_star.se * v / p.p_star.value};
}

double z(const Measured& table, const Measured& dem) { return (table.value - dem.value) / std::hypot(table.se, dem.se); }

std::string str(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << v;
  return o.str();
}

}  // namespace

double TableComparison::z_sxy() const { return z(table_sxy, dem_sxy); }
double TableComparison::z_p() const { return z(table_p, dem_p); }

TableComparison compare_with_table(const std::vector<MapPoint>& grid, const MapPoint& state, const std::string& kind) {
  TableComparison c;
  c.kind = kind, c.C = state.C, c.K_star = state.K_star, c.gamma_dot = state.gamma_dot;
  c.dem_sxy = state.sigma_xy, c.dem_p = pressure(state);
  const auto [sxy, p] = table_stress(grid, state.C, state.gamma_dot);
  double var_sxy = 0, var_p = 0;
  std::vector<MapPoint> moved = grid;
  for (std::size_t i = 0; i < grid.size(); ++i)
    for (Measured MapPoint::*q : {&MapPoint::sigma_xx, &MapPoint::sigma_yy, &MapPoint::sigma_zz, &MapPoint::sigma_xy}) {
      const Measured m = grid[i].*q;
      if (!(m.se > 0)) continue;
      (moved[i].*q).value = m.value + m.se;
      const auto [sxy1, p1] = table_stress(moved, state.C, state.gamma_dot);
      (moved[i].*q).value = m.value;
      var_sxy += (sxy1 - sxy) * (sxy1 - sxy), var_p += (p1 - p) * (p1 - p);
    }
  c.table_sxy = {sxy, std::sqrt(var_sxy)}, c.table_p = {p, std::sqrt(var_p)};
  return c;
}

std::vector<TableComparison> leave_one_out(const std::vector<MapPoint>& grid) {
  std::set<double> Cs, Ks;
  for (const MapPoint& p : grid) Cs.insert(p.C), Ks.insert(p.K_star);
  if (Cs.size() * Ks.size() != grid.size())
    throw InputError("leave-one-out needs every C of the map at every K* (" + std::to_string(grid.size()) +
                     " points, " + std::to_string(Cs.size()) + " C x " + std::to_string(Ks.size()) + " K*)");
  std::vector<TableComparison> out;
  auto without = [&](auto left_out) {
    std::vector<MapPoint> rest;
    for (const MapPoint& p : grid)
      if (!left_out(p)) rest.push_back(p);
    return rest;
  };
  for (const MapPoint& p : grid) {
    if (p.K_star != *Ks.begin() && p.K_star != *Ks.rbegin())
      out.push_back(compare_with_table(without([&](const MapPoint& q) { return &q == &p; }), p, "rate"));
    if (p.C != *Cs.begin() && p.C != *Cs.rbegin())
      out.push_back(compare_with_table(without([&](const MapPoint& q) { return q.C == p.C; }), p, "phi"));
  }
  return out;
}

void write_comparisons(const std::vector<TableComparison>& rows, const std::string& path) {
  std::ostringstream o;
  o << "kind,C,K_star,gamma_dot,sigma_xy_dem,sigma_xy_dem_se,sigma_xy_table,sigma_xy_table_se,z_sigma_xy,p_dem,p_dem_se,"
       "p_table,p_table_se,z_p\n"
    << std::setprecision(8);
  for (const auto& r : rows)
    o << r.kind << "," << r.C << "," << r.K_star << "," << r.gamma_dot << "," << r.dem_sxy.value << "," << r.dem_sxy.se
      << "," << r.table_sxy.value << "," << r.table_sxy.se << "," << r.z_sxy() << "," << r.dem_p.value << ","
      << r.dem_p.se << "," << r.table_p.value << "," << r.table_p.se << "," << r.z_p() << "\n";
  write_file_atomic(path, o.str());
}

std::vector<constitutive::InterpolationCheck> interpolation_checks(const std::vector<TableComparison>& loo) {
  std::vector<constitutive::InterpolationCheck> out;
  for (const auto& r : loo)
    out.push_back({r.kind, r.C, r.gamma_dot, r.z_sxy(), r.z_p(), r.table_sxy.value / r.dem_sxy.value - 1,
                   r.table_p.value / r.dem_p.value - 1});
  return out;
}

std::string interpolation_summary(const std::vector<TableComparison>& rows) {
  std::map<std::string, std::vector<const TableComparison*>> by_kind;
  for (const auto& r : rows) by_kind[r.kind].push_back(&r);
  std::ostringstream o;
  for (const auto& [kind, list] : by_kind) {
    int beyond = 0;
    const TableComparison* worst = nullptr;
    double zmax = -1;
    for (const TableComparison* r : list) {
      const double zr = std::max(std::abs(r->z_sxy()), std::abs(r->z_p()));
      beyond += zr > 2;
      if (zr > zmax) zmax = zr, worst = r;
    }
    o << (kind == "held-out" ? "held-out states" : "leave-one-out (" + kind + ")") << ": " << beyond << " of "
      << list.size() << " beyond 2 standard errors (sigma_xy or p); largest |z| " << str(zmax) << " at C = "
      << str(worst->C) << ", K* = " << str(worst->K_star) << " (sigma_xy " << str(100 * (worst->table_sxy.value / worst->dem_sxy.value - 1))
      << " %, p " << str(100 * (worst->table_p.value / worst->dem_p.value - 1)) << " % off)\n";
  }
  return o.str();
}

}  // namespace grainflow::map

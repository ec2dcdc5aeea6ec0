// `table` coefficient law: see table.h for the interpolation and rest rules, and
// table_interpolation.h for the one-dimensional rule.
#include "constitutive/coefficient_laws/table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "constitutive/coefficient_laws/dense_slow_flow.h"
#include "constitutive/coefficient_laws/table_interpolation.h"

namespace grainflow::constitutive {
namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The range checks admit the finite-difference probes of the default derivatives
// (constitutive/coefficient_law.cc: phi +- 1e-7, gamma_eq (1 + 1e-6)), so that a state at the
// edge of the table has derivatives; within these margins the end segment is continued.
constexpr double kPhiTolerance = 1e-6;     // in phi
constexpr double kGammaTolerance = 1e-5;   // in ln gamma_eq

}  // namespace

TableLaw::TableLaw(const ParametersFile& file, bool extrapolate, std::string where)
    : extrapolate_(extrapolate), gamma_min_(file.gamma_min), where_(std::move(where)) {
  struct Node {
    double ln_g, c[4], tau_p, inv_tau_f;
  };
  std::vector<std::pair<double, std::vector<Node>>> rows;  // phi -> its nodes
  for (const auto& p : file.points) {
    if (!(p.gamma_dot > 0) || !(p.tau_p.value > 0) || !(p.tau_f_model > 0))
      throw InputError(where_ + ": table point at phi = " + str(p.phi) + ", gamma_dot = " + str(p.gamma_dot) +
                       " needs gamma_dot > 0, tau_p > 0, tau_f > 0");
    Node n;
    n.ln_g = std::log(p.gamma_dot);
    for (int i = 0; i < 4; ++i) {
      n.c[i] = p.c[i].value;
      if (!std::isfinite(n.c[i]))
        throw InputError(where_ + ": c" + std::to_string(i + 1) + " at gamma_dot = " + str(p.gamma_dot) + " is not finite");
    }
    n.tau_p = p.tau_p.value;
    n.inv_tau_f = 1.0 / p.tau_f_model;
    auto row = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return std::abs(r.first - p.phi) < 1e-12; });
    if (row == rows.end()) {
      rows.push_back({p.phi, {}});
      row = rows.end() - 1;
    }
    for (const auto& m : row->second)
      if (std::abs(m.ln_g - n.ln_g) < 1e-12)
        throw InputError(where_ + ": two table points at phi = " + str(p.phi) + ", gamma_dot = " + str(p.gamma_dot));
    row->second.push_back(n);
  }
  if (rows.empty()) throw InputError(where_ + ": the table has no points");
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [phi, nodes] : rows) {
    std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.ln_g < b.ln_g; });
    Row r;
    r.phi = phi;
    for (const Node& n : nodes) {
      r.ln_g.push_back(n.ln_g);
      for (int i = 0; i < 4; ++i) r.c[i].push_back(n.c[i]);
      r.tau_p.push_back(n.tau_p);
      r.inv_tau_f.push_back(n.inv_tau_f);
    }
    rows_.push_back(std::move(r));
  }
  if (!(gamma_min_ > 0)) throw InputError(where_ + ": gamma_min must be positive");
  if (!extrapolate_)
    for (const auto& r : rows_)
      if (gamma_min_ < std::exp(r.ln_g.front()) * (1 - 1e-9))
        throw InputError(where_ + ": gamma_min = " + str(gamma_min_) + " is below the slowest calibrated rate " +
                         str(std::exp(r.ln_g.front())) + " at phi = " + str(r.phi) +
                         "; rest would need extrapolation: set Extrapolate = true");
}

bool TableLaw::Row::covers(double x) const {
  return x >= ln_g.front() - kGammaTolerance && x <= ln_g.back() + kGammaTolerance;
}

double TableLaw::phi_max() const { return extrapolate_ ? 1.0 : rows_.back().phi; }

double TableLaw::gamma_first() const {
  double g = INFINITY;
  for (const auto& r : rows_) g = std::min(g, std::exp(r.ln_g.front()));
  return g;
}

double TableLaw::gamma_last() const {
  double g = 0;
  for (const auto& r : rows_) g = std::max(g, std::exp(r.ln_g.back()));
  return g;
}

namespace {

Coefficients from_rates(double tau_p, double inv_tau_f, const double c[4]) {
  Coefficients k;
  k.c1 = c[0], k.c2 = c[1], k.c3 = c[2], k.c4 = c[3];
  k.tau_p = tau_p;
  k.tau_f = inv_tau_f > 0 ? 1.0 / inv_tau_f : INFINITY;
  return k;
}

}  // namespace

Coefficients TableLaw::at_row(const Row& row, double gamma) const {
  const double x = std::log(gamma);
  if (!extrapolate_ && !row.covers(x))
    throw InputError(where_ + ": gamma_eq = " + str(gamma) + " is outside the calibrated range [" +
                     str(std::exp(row.ln_g.front())) + ", " + str(std::exp(row.ln_g.back())) + "] at phi = " +
                     str(row.phi) + " (set Extrapolate = true to continue the end tangents)");
  if (row.ln_g.size() == 1) {
    // Rate-independent dense scaling about the single point (table.h).
    const double r = std::exp(x - row.ln_g[0]);
    const double c[4] = {row.c[0][0] * r, row.c[1][0], row.c[2][0], row.c[3][0]};
    // tau_p = kappa / gamma_eq with kappa = tau_p gamma at the calibrated point.
    return from_rates(dense_tau_p(dense_kappa(row.tau_p[0], std::exp(row.ln_g[0])), gamma), row.inv_tau_f[0], c);
  }
  double c[4];
  for (int j = 0; j < 4; ++j) c[j] = interpolate_line(row.ln_g, row.c[j], x, TableScale::LogWhereOneSign);
  return from_rates(interpolate_line(row.ln_g, row.tau_p, x, TableScale::Log),
                    std::max(0.0, interpolate_line(row.ln_g, row.inv_tau_f, x, TableScale::Linear)), c);
}

Coefficients TableLaw::evaluate(double phi, double gamma_eq) const {
  const double g = std::max(gamma_eq, gamma_min_);
  if (rows_.size() == 1) return at_row(rows_[0], g);
  const double tol = kPhiTolerance;
  if (!extrapolate_ && (phi < rows_.front().phi - tol || phi > rows_.back().phi + tol))
    throw InputError(where_ + ": phi = " + str(phi) + " is outside the calibrated range [" + str(rows_.front().phi) +
                     ", " + str(rows_.back().phi) + "] (set Extrapolate = true)");
  std::size_t i = 0;
  while (i + 2 < rows_.size() && phi > rows_[i + 1].phi) ++i;
  // The bracketing rows i, i + 1 and the neighbours whose rates cover g (table.h).
  const double x = std::log(g);
  std::size_t lo = i, hi = i + 1;
  if (lo > 0 && (extrapolate_ || rows_[lo - 1].covers(x))) --lo;
  if (hi + 1 < rows_.size() && (extrapolate_ || rows_[hi + 1].covers(x))) ++hi;
  std::vector<double> phis, c[4], tau_p, inv_tau_f;
  for (std::size_t r = lo; r <= hi; ++r) {
    const Coefficients k = at_row(rows_[r], g);
    phis.push_back(rows_[r].phi);
    const double kc[4] = {k.c1, k.c2, k.c3, k.c4};
    for (int j = 0; j < 4; ++j) c[j].push_back(kc[j]);
    tau_p.push_back(k.tau_p);
    inv_tau_f.push_back(1.0 / k.tau_f);
  }
  double kc[4];
  for (int j = 0; j < 4; ++j) kc[j] = interpolate_line(phis, c[j], phi, TableScale::LogWhereOneSign);
  return from_rates(interpolate_line(phis, tau_p, phi, TableScale::Log),
                    std::max(0.0, interpolate_line(phis, inv_tau_f, phi, TableScale::Linear)), kc);
}

namespace {

std::vector<ParameterSpec> table_parameters() {
  using K = PatternKind;
  return {
      {"Calibration file", "parameters.json", K::Text, 0, 0, "",
       "parameters.json written by `grainflow calibrate` (schema grainflow.parameters, version 1)"},
      {"Extrapolate", "false", K::Bool, 0, 0, "",
       "continue the end segments outside the calibrated range (otherwise an input error)"},
  };
}

}  // namespace

GRAINFLOW_REGISTER(CoefficientLaw, "table",
                   "c1..c4, tau_p, tau_f interpolated over (phi, gamma_eq) from a calibration's parameters.json",
                   table_parameters(), [](const ParameterValues& v) {
                     const std::string file = v.text("Calibration file");
                     return std::unique_ptr<CoefficientLaw>(
                         new TableLaw(read_parameters_file(file), v.boolean("Extrapolate"), file));
                   })

}  // namespace grainflow::constitutive

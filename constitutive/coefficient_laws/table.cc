// `table` coefficient law: see table.h for the interpolation and rest rules.
#include "constitutive/coefficient_laws/table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "constitutive/coefficient_laws/dense_slow_flow.h"

namespace grainflow::constitutive {
namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Interpolates (or extrapolates) between (x0, y0) and (x1, y1) at x; a piecewise power law
/// where both ends share a sign and are non-zero.
double blend_coefficient(double x0, double y0, double x1, double y1, double x) {
  const double w = (x - x0) / (x1 - x0);
  if (y0 != 0 && y1 != 0 && (y0 > 0) == (y1 > 0)) {
    const double s = y0 > 0 ? 1.0 : -1.0;
    return s * std::exp((1 - w) * std::log(std::abs(y0)) + w * std::log(std::abs(y1)));
  }
  return (1 - w) * y0 + w * y1;
}

// The range checks admit the finite-difference probes of the default derivatives
// (constitutive/coefficient_law.cc: phi +- 1e-7, gamma_eq (1 + 1e-6)), so that a state at the
// edge of the table has derivatives; within these margins the end segment is continued.
constexpr double kPhiTolerance = 1e-6;     // in phi
constexpr double kGammaTolerance = 1e-5;   // in ln gamma_eq

}  // namespace

TableLaw::TableLaw(const ParametersFile& file, bool extrapolate, std::string where)
    : extrapolate_(extrapolate), gamma_min_(file.gamma_min), where_(std::move(where)) {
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
    n.ln_tau_p = std::log(p.tau_p.value);
    n.inv_tau_f = 1.0 / p.tau_f_model;
    auto row = std::find_if(rows_.begin(), rows_.end(), [&](const Row& r) { return std::abs(r.phi - p.phi) < 1e-12; });
    if (row == rows_.end()) {
      rows_.push_back({p.phi, {}});
      row = rows_.end() - 1;
    }
    for (const auto& m : row->nodes)
      if (std::abs(m.ln_g - n.ln_g) < 1e-12)
        throw InputError(where_ + ": two table points at phi = " + str(p.phi) + ", gamma_dot = " + str(p.gamma_dot));
    row->nodes.push_back(n);
  }
  if (rows_.empty()) throw InputError(where_ + ": the table has no points");
  std::sort(rows_.begin(), rows_.end(), [](const Row& a, const Row& b) { return a.phi < b.phi; });
  for (auto& r : rows_)
    std::sort(r.nodes.begin(), r.nodes.end(), [](const Node& a, const Node& b) { return a.ln_g < b.ln_g; });
  if (!(gamma_min_ > 0)) throw InputError(where_ + ": gamma_min must be positive");
  if (!extrapolate_)
    for (const auto& r : rows_)
      if (gamma_min_ < std::exp(r.nodes.front().ln_g) * (1 - 1e-9))
        throw InputError(where_ + ": gamma_min = " + str(gamma_min_) + " is below the slowest calibrated rate " +
                         str(std::exp(r.nodes.front().ln_g)) + " at phi = " + str(r.phi) +
                         "; rest would need extrapolation: set Extrapolate = true");
}

double TableLaw::phi_max() const { return extrapolate_ ? 1.0 : rows_.back().phi; }

double TableLaw::gamma_first() const {
  double g = INFINITY;
  for (const auto& r : rows_) g = std::min(g, std::exp(r.nodes.front().ln_g));
  return g;
}

double TableLaw::gamma_last() const {
  double g = 0;
  for (const auto& r : rows_) g = std::max(g, std::exp(r.nodes.back().ln_g));
  return g;
}

Coefficients TableLaw::at_row(const Row& row, double gamma) const {
  const double x = std::log(gamma);
  const auto& n = row.nodes;
  const double tol = kGammaTolerance;
  if (!extrapolate_ && (x < n.front().ln_g - tol || x > n.back().ln_g + tol))
    throw InputError(where_ + ": gamma_eq = " + str(gamma) + " is outside the calibrated range [" +
                     str(std::exp(n.front().ln_g)) + ", " + str(std::exp(n.back().ln_g)) + "] at phi = " + str(row.phi) +
                     " (set Extrapolate = true to continue the end segments)");
  Coefficients k;
  double* c[4] = {&k.c1, &k.c2, &k.c3, &k.c4};
  if (n.size() == 1) {
    // Rate-independent dense scaling about the single point (table.h).
    const double r = std::exp(x - n[0].ln_g);
    const double scale[4] = {r, 1.0, 1.0, 1.0};
    for (int i = 0; i < 4; ++i) *c[i] = n[0].c[i] * scale[i];
    // tau_p = kappa / gamma_eq with kappa = tau_p gamma at the calibrated point.
    k.tau_p = dense_tau_p(dense_kappa(std::exp(n[0].ln_tau_p), std::exp(n[0].ln_g)), gamma);
    k.tau_f = n[0].inv_tau_f > 0 ? 1.0 / n[0].inv_tau_f : INFINITY;
    return k;
  }
  std::size_t i = 0;
  while (i + 2 < n.size() && x > n[i + 1].ln_g) ++i;
  const Node &a = n[i], &b = n[i + 1];
  if (std::abs(x - a.ln_g) < 1e-14 || std::abs(x - b.ln_g) < 1e-14) {
    const Node& e = std::abs(x - a.ln_g) < 1e-14 ? a : b;  // exact at a node
    for (int j = 0; j < 4; ++j) *c[j] = e.c[j];
    k.tau_p = std::exp(e.ln_tau_p);
    k.tau_f = e.inv_tau_f > 0 ? 1.0 / e.inv_tau_f : INFINITY;
    return k;
  }
  const double w = (x - a.ln_g) / (b.ln_g - a.ln_g);
  for (int j = 0; j < 4; ++j) *c[j] = blend_coefficient(a.ln_g, a.c[j], b.ln_g, b.c[j], x);
  k.tau_p = std::exp((1 - w) * a.ln_tau_p + w * b.ln_tau_p);
  const double inv_tf = std::max(0.0, (1 - w) * a.inv_tau_f + w * b.inv_tau_f);
  k.tau_f = inv_tf > 0 ? 1.0 / inv_tf : INFINITY;
  return k;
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
  const Row &a = rows_[i], &b = rows_[i + 1];
  const double w = (phi - a.phi) / (b.phi - a.phi);
  const Coefficients ka = at_row(a, g), kb = at_row(b, g);
  Coefficients k;
  k.c1 = (1 - w) * ka.c1 + w * kb.c1;
  k.c2 = (1 - w) * ka.c2 + w * kb.c2;
  k.c3 = (1 - w) * ka.c3 + w * kb.c3;
  k.c4 = (1 - w) * ka.c4 + w * kb.c4;
  k.tau_p = std::exp((1 - w) * std::log(ka.tau_p) + w * std::log(kb.tau_p));
  const double inv_tf = std::max(0.0, (1 - w) / ka.tau_f + w / kb.tau_f);
  k.tau_f = inv_tf > 0 ? 1.0 / inv_tf : INFINITY;
  return k;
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

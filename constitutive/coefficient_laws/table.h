// `table`: coefficients calibrated at a set of states (phi, gamma_dot) and read from a
// parameters.json (table_file.h), interpolated between them.
//
// Interpolation (the rule of table_interpolation.h: monotone cubics through the nodes, exact
// at every node): at each tabulated phi along ln gamma_eq, then across the phi rows at that
// gamma_eq, in the same variables both ways:
//   tau_p:   ln tau_p (tau_p > 0);
//   1/tau_f: the rate 1/tau_f itself (so tau_f = inf is exact);
//   c1..c4:  ln|c| on a segment whose ends share a sign (piecewise power laws in gamma_eq,
//            exponential in phi), c itself across a sign change.
// A segment uses its two nodes and one more on each side where there is one (a row for phi,
// if its rates cover gamma_eq), so four rows and four rates at most enter a state.
// Outside [g_first, g_last] (or the phi range) the law throws InputError unless
// `Extrapolate = true`; it then continues the end tangents. (The check admits 1e-6 in phi and
// 1e-5 relative in gamma_eq, the margins of the derivatives' finite-difference probes.) A table with one rate at some phi
// extrapolates with the dense law of seed 001, tau_p = kappa/gamma_eq (kappa = tau_p gamma_dot
// of the point), c1 ~ gamma_eq (so the isotropic stress c1 tau at rest stays that of the
// point) and c2, c3, c4 held at the point's values (c4 ~ 1/gamma_eq would make the start-up
// jump c4(rest) D diverge, since a jump uses c4 before it).
// Rest: the law is evaluated at max(gamma_eq, gamma_min), gamma_min from the file (by
// default the slowest calibrated rate). A gamma_min below the table needs Extrapolate = true.
#pragma once

#include <string>
#include <vector>

#include "constitutive/coefficient_laws/table_file.h"
#include "constitutive/coefficient_law.h"

namespace grainflow::constitutive {

class TableLaw final : public CoefficientLaw {
 public:
  /// `where` names the source in error messages (the file path).
  TableLaw(const ParametersFile& file, bool extrapolate, std::string where);

  Coefficients evaluate(double phi, double gamma_eq) const override;
  bool depends_on_phi() const override { return rows_.size() > 1; }
  double gamma_min() const override { return gamma_min_; }
  double phi_max() const override;
  /// Smallest and largest tabulated rate over every phi.
  double gamma_first() const;
  double gamma_last() const;

 private:
  struct Row {
    double phi;
    // The nodes by increasing rate: ln gamma_dot, c1..c4, tau_p, 1/tau_f.
    std::vector<double> ln_g, c[4], tau_p, inv_tau_f;
    bool covers(double ln_gamma) const;
  };
  Coefficients at_row(const Row& row, double gamma) const;
  std::vector<Row> rows_;  // sorted by phi
  bool extrapolate_;
  double gamma_min_;
  std::string where_;
};

}  // namespace grainflow::constitutive

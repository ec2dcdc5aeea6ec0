// `table`: coefficients calibrated at a set of states (phi, gamma_dot) and read from a
// parameters.json (table_file.h), interpolated between them.
//
// Interpolation in gamma_eq at each tabulated phi, between neighbouring rates g_a < g_b:
//   tau_p:         ln tau_p linear in ln gamma_eq (piecewise power law; tau_p > 0);
//   1/tau_f:       linear in ln gamma_eq (the rate 1/tau_f, so tau_f = inf is exact);
//   c1..c4:        piecewise power law (ln|c| linear in ln gamma_eq) where c(g_a), c(g_b) are
//                  non-zero with the same sign, otherwise c linear in ln gamma_eq.
// At a tabulated rate the law returns the tabulated numbers exactly. Between tabulated phi
// the two interpolants are blended linearly in phi.
// Outside [g_first, g_last] (or the phi range) the law throws InputError unless
// `Extrapolate = true`; it then continues the end segment. (The check admits 1e-6 in phi and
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
  struct Node {
    double ln_g;
    double c[4];
    double ln_tau_p;
    double inv_tau_f;
  };
  struct Row {
    double phi;
    std::vector<Node> nodes;  // sorted by rate
  };
  Coefficients at_row(const Row& row, double gamma) const;
  std::vector<Row> rows_;  // sorted by phi
  bool extrapolate_;
  double gamma_min_;
  std::string where_;
};

}  // namespace grainflow::constitutive

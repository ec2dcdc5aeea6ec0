// Which data determine which parameter of a least-squares fit (docs/structure.md,
// "Calibration"): the Jacobian-based (linearised) covariance s^2 (J_S^T J_S)^+ of the
// weighted residual Jacobian J at the fit, restricted to the rows S of a subset of the runs
// (one protocol, or several), with s^2 the residual variance of the whole fit. A parameter
// whose one-sigma interval from a subset is wider than a set fraction of its size is not
// determined by that subset; a parameter no subset determines is to be fixed.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace grainflow::calibration {

struct RowSubset {
  std::string name;       // e.g. "start-up", "start-up + cessation"
  std::vector<int> rows;  // rows of J
};

struct Identifiability {
  std::vector<std::string> names;  // parameters (columns of J)
  Eigen::VectorXd value, scale;    // estimate and the size sigma is compared with
  std::vector<std::string> subsets;
  Eigen::MatrixXd sigma;                     // parameters x subsets (inf: a null direction)
  std::vector<Eigen::MatrixXd> correlation;  // per subset
  /// sigma / scale of parameter j from subset k.
  double relative(int j, int k) const { return sigma(j, k) / scale[j]; }
};

/// scale[j] = max(|value[j]|, typical[j]).
Identifiability identifiability(const Eigen::MatrixXd& J, double residual_variance, const std::vector<std::string>& names,
                                const Eigen::VectorXd& value, const Eigen::VectorXd& typical,
                                const std::vector<RowSubset>& subsets);

/// Parameters whose relative sigma from subset k exceeds `threshold`.
std::vector<std::string> undetermined(const Identifiability& id, int k, double threshold);

/// Markdown: one row per parameter, relative one-sigma intervals per subset ("> 100 %" and
/// bold where above the threshold), then the largest correlations of the last subset.
std::string identifiability_table(const Identifiability& id, double threshold);

}  // namespace grainflow::calibration

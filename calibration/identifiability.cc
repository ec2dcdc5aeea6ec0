#include "calibration/identifiability.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/parameters.h"

namespace grainflow::calibration {

Identifiability identifiability(const Eigen::MatrixXd& J, double s2, const std::vector<std::string>& names,
                                const Eigen::VectorXd& value, const Eigen::VectorXd& typical,
                                const std::vector<RowSubset>& subsets) {
  const int n = int(J.cols());
  if (int(names.size()) != n || value.size() != n || typical.size() != n)
    throw InputError("identifiability: names, values and typical sizes must match the Jacobian's columns");
  Identifiability id;
  id.names = names;
  id.value = value;
  id.scale = value.cwiseAbs().cwiseMax(typical.cwiseAbs());
  id.sigma.resize(n, long(subsets.size()));
  for (std::size_t k = 0; k < subsets.size(); ++k) {
    id.subsets.push_back(subsets[k].name);
    Eigen::MatrixXd Js(subsets[k].rows.size(), n);
    for (std::size_t i = 0; i < subsets[k].rows.size(); ++i) {
      const int r = subsets[k].rows[i];
      if (r < 0 || r >= J.rows()) throw InputError("identifiability: row outside the Jacobian in '" + subsets[k].name + "'");
      Js.row(long(i)) = J.row(r);
    }
    // Columns scaled to unit size first, so that the cut-off of the pseudo-inverse is
    // relative to the parameters' own sizes.
    const Eigen::MatrixXd Jn = Js * id.scale.asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jn, Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();  // min(rows, n) of them: the rest are 0
    const double cut = 1e-10 * (sv.size() ? sv[0] : 0.0);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    std::vector<bool> null_direction(n, false);
    for (int m = 0; m < n; ++m) {
      const Eigen::VectorXd v = svd.matrixV().col(m);
      const double svm = m < sv.size() ? sv[m] : 0.0;
      if (svm > cut && svm > 0) {
        C += v * v.transpose() / (svm * svm);
      } else {
        for (int j = 0; j < n; ++j)
          if (std::abs(v[j]) > 1e-3) null_direction[j] = true;
      }
    }
    C = s2 * id.scale.asDiagonal() * C * id.scale.asDiagonal();
    Eigen::MatrixXd R(n, n);
    for (int a = 0; a < n; ++a) {
      id.sigma(a, long(k)) = null_direction[a] ? std::numeric_limits<double>::infinity() : std::sqrt(C(a, a));
      for (int b = 0; b < n; ++b) R(a, b) = C(a, b) / std::sqrt(C(a, a) * C(b, b));
    }
    id.correlation.push_back(R);
  }
  return id;
}

std::vector<std::string> undetermined(const Identifiability& id, int k, double threshold) {
  std::vector<std::string> out;
  for (std::size_t j = 0; j < id.names.size(); ++j)
    if (!(id.relative(int(j), k) <= threshold)) out.push_back(id.names[j]);
  return out;
}

std::string identifiability_table(const Identifiability& id, double threshold) {
  std::ostringstream md;
  md << "| parameter | value |";
  for (const auto& s : id.subsets) md << " " << s << " |";
  md << "\n|---|---|";
  for (std::size_t k = 0; k < id.subsets.size(); ++k) md << "---|";
  md << "\n";
  char buf[64];
  for (std::size_t j = 0; j < id.names.size(); ++j) {
    std::snprintf(buf, sizeof buf, "%.4g", id.value[long(j)]);
    md << "| " << id.names[j] << " | " << buf << " |";
    for (std::size_t k = 0; k < id.subsets.size(); ++k) {
      const double r = id.relative(int(j), int(k));
      if (!(r <= 1.0))
        md << " **> 100 %** |";
      else {
        std::snprintf(buf, sizeof buf, "%.2g %%", 100 * r);
        md << (r > threshold ? " **" : " ") << buf << (r > threshold ? "** |" : " |");
      }
    }
    md << "\n";
  }
  if (!id.correlation.empty()) {
    const Eigen::MatrixXd& R = id.correlation.back();
    md << "\nCorrelations above 0.9 in magnitude (" << id.subsets.back() << "):";
    bool any = false;
    for (int a = 0; a < R.rows(); ++a)
      for (int b = a + 1; b < R.cols(); ++b)
        if (std::abs(R(a, b)) > 0.9) {
          std::snprintf(buf, sizeof buf, "%.3f", R(a, b));
          md << (any ? ";" : "") << " " << id.names[a] << " / " << id.names[b] << " " << buf;
          any = true;
        }
    md << (any ? "" : " none") << ".\n";
  }
  return md.str();
}

}  // namespace grainflow::calibration

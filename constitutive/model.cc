#include "constitutive/model.h"

#include <cmath>
#include <sstream>

namespace grainflow::constitutive {

std::vector<std::string> Model::state_names() const {
  std::vector<std::string> n = {"sp_xx", "sp_yy", "sp_zz", "sp_xy", "sp_xz", "sp_yz", "phi"};
  for (int i = 7; i < state_size(); ++i) n.push_back("q" + std::to_string(i - 7));
  return n;
}

State Model::rest_state(double phi) const {
  State y = State::Zero(state_size());
  y[kPhi] = phi;
  return y;
}

Mat3 Model::steady_shear_stress(double gamma_dot, double phi) const {
  if (gamma_dot == 0) return Mat3::Zero();
  const Mat3 L = simple_shear(gamma_dot);
  return stress(steady_state(L, phi), L);
}

void Model::rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const {
  const int n = state_size();
  J.resize(n, n);
  State yp = y, ym = y, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
    yp[j] = y[j] + h;
    ym[j] = y[j] - h;
    rate(yp, L, Ldot, fp);
    rate(ym, L, Ldot, fm);
    J.col(j) = (fp - fm) / (2 * h);
    yp[j] = ym[j] = y[j];
  }
}

std::unique_ptr<Model> create_model(const ParameterValues& material) {
  return ModelRegistry::instance().create(material.text("Model"), material);
}

void check_finite(const State& y, const std::string& where) {
  for (int i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i])) {
      std::ostringstream msg;
      msg << "non-finite state component " << i << " (" << y[i] << ") " << where;
      throw NumericalError(msg.str());
    }
}

}  // namespace grainflow::constitutive

#include "constitutive/mu_i.h"

#include <cmath>
#include <sstream>

namespace grainflow::constitutive {

double MuIParameters::friction(double I) const {
  if (!(I > 0)) return mu_s;
  return mu_s + (mu_2 - mu_s) / (1.0 + I_0 / I);
}

double MuIParameters::inertial_number(double phi) const {
  if (!(phi < phi_max)) {
    std::ostringstream m;
    m.precision(10);
    m << "mu_i: phi = " << phi << " is at or above Material/mu_i/phi_max = " << phi_max
      << ": phi(I) = phi_max - b I has no flowing state there (I -> 0, p -> infinity; the packing is jammed)";
    throw NumericalError(m.str());
  }
  return (phi_max - phi) / phi_slope;
}

double MuIParameters::pressure(double gamma_eq, double I) const {
  const double r = gamma_eq * grain_diameter / I;
  return grain_density * r * r;
}

void MuIParameters::check() const {
  if (mu_2 < mu_s) {
    std::ostringstream m;
    m << "Material/mu_i/mu_2 = " << mu_2 << " is below Material/mu_i/mu_s = " << mu_s
      << ": mu(I) rises from mu_s at I = 0 to mu_2 at large I (mu_2 >= mu_s)";
    throw InputError(m.str());
  }
}

MuI::MuI(const MuIParameters& p) : p_(p) { p_.check(); }

State MuI::steady_state(const Mat3& L, double phi) const {
  // The inversion of phi(I) is where a flowing state can fail to exist.
  if (Kinematics(L).gamma_eq > 0) p_.inertial_number(phi);
  return rest_state(phi);
}

Mat3 MuI::stress(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return Mat3::Zero();
  const double I = p_.inertial_number(y[kPhi]);
  const double p = p_.pressure(k.gamma_eq, I);
  if (!std::isfinite(p)) {
    std::ostringstream m;
    m << "mu_i: the pressure rho_s (gamma_eq d / I)^2 overflows at gamma_eq = " << k.gamma_eq << ", I = " << I
      << " (check Material/mu_i/grain_diameter, grain_density, phi_slope)";
    throw NumericalError(m.str());
  }
  const Mat3 Dd = k.D - (k.D.trace() / 3.0) * Mat3::Identity();
  const double g_dev = std::sqrt(2.0 * Dd.squaredNorm());
  Mat3 sigma = -p * Mat3::Identity();
  // A pure dilation (D' = 0) has no shear direction: no deviator.
  if (g_dev > 0) sigma += (p_.friction(I) * p * 2.0 / g_dev) * Dd;
  return sigma;
}

void MuI::rate(const State& y, const Mat3& L, const Mat3&, State& ydot) const {
  ydot = State::Zero(7);
  ydot[kPhi] = -y[kPhi] * L.trace();
}

void MuI::rate_jacobian(const State&, const Mat3& L, const Mat3&, Eigen::MatrixXd& J) const {
  J = Eigen::MatrixXd::Zero(7, 7);
  J(kPhi, kPhi) = -L.trace();
}

void MuI::jump(State&, const Mat3&, const Mat3&) const {}

bool MuI::affine_rate(double, const Mat3& L, const Mat3&, Eigen::MatrixXd& A, Eigen::VectorXd& b) const {
  A = Eigen::MatrixXd::Zero(7, 7);
  b = Eigen::VectorXd::Zero(7);
  A(kPhi, kPhi) = -L.trace();
  return true;
}

MuIParameters mu_i_parameters(const ParameterValues& v) {
  MuIParameters p;
  p.mu_s = v.real("mu_s");
  p.mu_2 = v.real("mu_2");
  p.I_0 = v.real("I0");
  p.phi_max = v.real("phi_max");
  p.phi_slope = v.real("phi_slope");
  p.grain_diameter = v.real("grain_diameter");
  p.grain_density = v.real("grain_density");
  p.check();
  if (v.has("Volume fraction") && !(v.real("Volume fraction") < p.phi_max)) {
    std::ostringstream m;
    m << "Material/Volume fraction = " << v.real("Volume fraction") << " is at or above Material/mu_i/phi_max = "
      << p.phi_max << ": the volume-controlled mu(I) law has no flowing state there (jammed)";
    throw InputError(m.str());
  }
  return p;
}

namespace {
std::vector<ParameterSpec> mu_i_parameter_specs() {
  using K = PatternKind;
  const MuIParameters d;
  auto num = [](double x) {
    std::ostringstream s;
    s.precision(15);
    s << x;
    return s.str();
  };
  return {
      {"mu_s", num(d.mu_s), K::Double, 0, 10, "", "mu_i: mu_s, friction coefficient mu(I) at I -> 0 [-]"},
      {"mu_2", num(d.mu_2), K::Double, 0, 10, "", "mu_i: mu_2 >= mu_s, friction coefficient mu(I) at I -> inf [-]"},
      {"I0", num(d.I_0), K::Double, 1e-12, 1e12, "",
       "mu_i: I_0, inertial number where mu = (mu_s + mu_2)/2, mu(I) = mu_s + (mu_2 - mu_s)/(1 + I_0/I) [-]"},
      {"phi_max", num(d.phi_max), K::Double, 1e-6, 0.74048, "",
       "mu_i: phi_max, volume fraction at I -> 0 of phi(I) = phi_max - b I; Volume fraction must lie below [-]"},
      {"phi_slope", num(d.phi_slope), K::Double, 1e-12, 1e12, "",
       "mu_i: b, slope of phi(I) = phi_max - b I; at fixed phi, I = (phi_max - phi)/b [-]"},
      {"grain_diameter", num(d.grain_diameter), K::Double, 1e-300, 1e300, "",
       "mu_i: d, grain diameter in I = gamma_eq d sqrt(rho_s/p) [length]"},
      {"grain_density", num(d.grain_density), K::Double, 1e-300, 1e300, "",
       "mu_i: rho_s, density of the grain material (not of the packing) in I = gamma_eq d sqrt(rho_s/p) "
       "[mass/length^3]"},
  };
}
}  // namespace

GRAINFLOW_REGISTER(Model, "mu_i",
                   "mu(I) with phi(I), volume-controlled, no memory (docs/model.md, mu(I) law)",
                   mu_i_parameter_specs(),
                   [](const ParameterValues& v) { return std::unique_ptr<Model>(new MuI(mu_i_parameters(v))); })

}  // namespace grainflow::constitutive

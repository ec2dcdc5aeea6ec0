#include "constitutive/structure/structured_zr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "constitutive/jaumann.h"
#include "constitutive/zhang_rauenzahn.h"
#include "constitutive/zr_production.h"

namespace grainflow::constitutive {

namespace {

Mat3 deviator(const Mat3& A) { return A - A.trace() / 3.0 * Mat3::Identity(); }

/// d(a:B)/d(a in Voigt) for symmetric B: off-diagonal components count twice.
Eigen::Matrix<double, 1, 6> contraction_gradient(const Mat3& B) {
  Eigen::Matrix<double, 1, 6> g;
  g << B(0, 0), B(1, 1), B(2, 2), 2 * B(0, 1), 2 * B(0, 2), 2 * B(1, 2);
  return g;
}

double positive_power(double z, double n) { return std::pow(std::max(z, 0.0), n); }
double positive_power_derivative(double z, double n) {
  if (n == 0) return 0;
  return z > 0 ? n * std::pow(z, n - 1) : (n == 1 ? 1.0 : 0.0);
}

}  // namespace

StructuredZR::StructuredZR(std::unique_ptr<CoefficientLaw> law, const StructureParameters& p)
    : law_(std::move(law)), p_(p) {
  if (!(p_.beta > 0)) throw InputError("Material/structured_zr/fabric_rate must be positive");
  // The fabric targets -a D'/g have |a D'/g| <= a/sqrt 2 (|D'| <= g/sqrt 2): inside the
  // fabric domain |a| <= sqrt(2/3) for a <= 2/sqrt 3.
  constexpr double a_max = 2 * kFabricBound / 1.4142135623730951 + 1e-12;
  if (!(p_.a_s > 0 && p_.a_s <= a_max))
    throw InputError("Material/structured_zr/fabric_amplitude must be in (0, 2/sqrt 3]: a larger steady fabric is no fabric of contacts");
  if (!(p_.k_build > 0)) throw InputError("Material/structured_zr/network_build must be positive");
  if (!(p_.k_break >= 0)) throw InputError("Material/structured_zr/network_break must be non-negative");
  if (!(p_.n_zeta >= 0)) throw InputError("Material/structured_zr/network_exponent must be non-negative");
  if (!(p_.zeta_rest >= 0)) throw InputError("Material/structured_zr/network_rest must be non-negative");
  if (!(p_.q_alignment >= 0)) throw InputError("Material/structured_zr/network_alignment must be non-negative");
  // Steady fabric in simple shear u_x = g y (see docs/structure.md): with a = [[q1, q],[q, -q1]]
  // in the shear plane, 0 = g q - beta g q1 and 0 = -g q1 - beta g (q + a_s/2), so
  // q = -a_s beta^2 / (2 (1 + beta^2)) and a:D' = q g: m = -q.
  m_ = p_.a_s * p_.beta * p_.beta / (2.0 * (1.0 + p_.beta * p_.beta));
  if (!(p_.beta_network >= 0)) throw InputError("Material/structured_zr/network_fabric_rate must be non-negative");
  if (!(p_.q_creation >= 0)) throw InputError("Material/structured_zr/network_creation_alignment must be non-negative");
  if (!(p_.r_break >= 1)) throw InputError("Material/structured_zr/network_break_exponent must be at least 1");
  if (!(p_.a_renewal >= 0 && p_.a_renewal <= a_max)) throw InputError("Material/structured_zr/fabric_renewal must be in [0, 2/sqrt 3]");
  if (!(p_.v_floor >= 0 && p_.v_floor < 1)) throw InputError("Material/structured_zr/network_viscous_floor must be in [0, 1)");
  if (!(p_.zeta_rigid >= 0 && p_.zeta_rigid < 1))
    throw InputError("Material/structured_zr/network_rigidity must be in [0, 1)");
  if (!(p_.unloading >= 0)) throw InputError("Material/structured_zr/network_unloading must be non-negative");
  if (!(p_.q_production >= 0)) throw InputError("Material/structured_zr/network_load_alignment must be non-negative");
  if (!(p_.w_break_contact >= 0 && p_.w_break_contact <= 1))
    throw InputError("Material/structured_zr/network_break_contact must be in [0, 1]");
  if (!(p_.phi_jamming >= 0 && p_.phi_jamming < 0.74))
    throw InputError("Material/structured_zr/network_rigidity_jamming must be in [0, 0.74)");
  if (!(p_.jamming_width > 0)) throw InputError("Material/structured_zr/network_rigidity_jamming_width must be positive");
  if (p_.phi_jamming > 0 && p_.zeta_rigid == 0)
    throw InputError("Material/structured_zr/network_rigidity_jamming > 0 needs Material/structured_zr/network_rigidity > 0: "
                     "it moves the rigidity threshold across states");
  if (!(p_.k_extension >= 0)) throw InputError("Material/structured_zr/network_extension_stiffness must be non-negative");
  if (!(p_.chi_extension >= 0 && p_.chi_extension <= 1))
    throw InputError("Material/structured_zr/network_extension_opening must be in [0, 1]");
  if (!(p_.k_load_opening >= 0)) throw InputError("Material/structured_zr/network_load_opening must be non-negative");
  if (!(p_.kappa_load > 0)) throw InputError("Material/structured_zr/network_load_exponent must be positive");
  if (!(p_.nu_pressure >= 0)) throw InputError("Material/structured_zr/network_break_pressure_exponent must be non-negative");
  if (!(p_.k_collapse >= 0)) throw InputError("Material/structured_zr/network_collapse must be non-negative");
  if (p_.k_collapse > 0 && p_.zeta_rigid == 0)
    throw InputError("Material/structured_zr/network_collapse > 0 needs Material/structured_zr/network_rigidity > 0: "
                     "the network collapses below the rigidity threshold");
  const double bn = p_.beta_network;
  m_network_ = p_.a_s * bn * bn / (2.0 * (1.0 + bn * bn));
  fabric_scale_max_ = (a_max - 1e-12) / std::max(p_.a_s, p_.a_renewal);
}

double StructuredZR::fabric_scale(double phi) const {
  if (p_.kappa_fabric == 0) return 1.0;
  return std::min(std::exp(-p_.kappa_fabric * (phi - p_.phi_break)), fabric_scale_max_);
}

std::vector<std::string> StructuredZR::state_names() const {
  std::vector<std::string> n = {"sp_xx", "sp_yy", "sp_zz", "sp_xy", "sp_xz", "sp_yz", "phi",
                                "zeta",  "a_xx",  "a_yy",  "a_zz",  "a_xy",  "a_xz",  "a_yz"};
  if (p_.beta_network > 0)
    for (const char* c : {"an_xx", "an_yy", "an_zz", "an_xy", "an_xz", "an_yz"}) n.push_back(c);
  return n;
}

State StructuredZR::rest_state(double phi) const {
  State y = State::Zero(state_size());
  y[kPhi] = phi;
  y[kZeta] = p_.zeta_rest;
  return y;
}

double StructuredZR::misfit(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return 0.0;
  const double x = 0.5 * (1 - break_alignment(y, L));  // (1 - s_d)/2 in [0, 1]
  return 2 * k.gamma_eq * (p_.r_break == 1 ? x : std::pow(x, p_.r_break));
}

double StructuredZR::raw_alignment(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return 1.0;
  const Mat3 a = from_voigt(y.segment<6>(network_fabric_index()));
  return -(a.array() * deviator(k.D).array()).sum() / (network_scale(y[kPhi]) * k.gamma_eq);
}

double StructuredZR::alignment(const State& y, const Mat3& L) const {
  return std::clamp(raw_alignment(y, L), -1.0, 1.0);
}

double StructuredZR::raw_contact_alignment(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return 1.0;
  const Mat3 a = from_voigt(y.segment<6>(kFabric));
  return -(a.array() * deviator(k.D).array()).sum() / (alignment_scale(y[kPhi]) * k.gamma_eq);
}

double StructuredZR::contact_alignment(const State& y, const Mat3& L) const {
  return std::clamp(raw_contact_alignment(y, L), -1.0, 1.0);
}

double StructuredZR::break_alignment(const State& y, const Mat3& L) const {
  // Without a load-bearing fabric both alignments are the measured fabric's: w has no effect.
  const double w = p_.beta_network > 0 ? p_.w_break_contact : 0.0;
  if (w == 0) return alignment(y, L);
  return (1 - w) * alignment(y, L) + w * contact_alignment(y, L);
}

void StructuredZR::check_admissible(const State& y, const std::string& where) const {
  auto fail = [&](const std::string& what, double v, const std::string& bound) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    throw NumericalError("structured_zr: " + what + " = " + buf + " outside the law's domain (" + bound + ") " + where);
  };
  constexpr double tol = 1e-6;
  if (!(y[kZeta] >= -tol)) fail("network density zeta", y[kZeta], "zeta >= 0");
  const double a = from_voigt(y.segment<6>(kFabric)).norm();
  if (!(a <= kFabricBound + tol)) fail("|fabric deviator a|", a, "|a| <= sqrt(2/3)");
  if (p_.beta_network > 0) {
    const double an = from_voigt(y.segment<6>(kNetworkFabric)).norm();
    if (!(an <= kFabricBound + tol)) fail("|load-bearing fabric a_n|", an, "|a_n| <= sqrt(2/3)");
  }
}

double StructuredZR::break_rate(double phi) const {
  return p_.kappa_break == 0 ? p_.k_break : p_.k_break * std::exp(-p_.kappa_break * (phi - p_.phi_break));
}

template <class F>
double StructuredZR::at_shear_rate(const State& y, const Mat3& L, double at_rest, F f) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return at_rest;
  const Coefficients c = law_->evaluate(y[kPhi], k.gamma_eq);
  return f(k.gamma_eq, production(y[kPhi], k, c), c);
}

double StructuredZR::pressure_break_factor(const State& y, const Mat3& L) const {
  if (p_.nu_pressure == 0) return 1.0;
  return at_shear_rate(y, L, 1.0, [&](double, const Mat3& P, const Coefficients& c) {
    return pressure_break_factor(y, P, c);
  });
}

double StructuredZR::pressure_break_factor(const State& y, const Mat3& P, const Coefficients& c) const {
  if (p_.nu_pressure == 0) return 1.0;
  const double p_ref = reference_pressure(P, c);
  if (!(p_ref > 0)) return 1.0;
  return std::pow(p_ref / std::max(network_pressure(y), kPressureFloor * p_ref), p_.nu_pressure);
}

double StructuredZR::reference_pressure(const Mat3& P, const Coefficients& c) const {
  // The trace of the spin terms vanishes: the ZR steady structural pressure is tau tr(P)/3
  // exactly, in every flow (sign: compression has a negative trace).
  return -P.trace() / (3.0 * c.inv_tau());
}

double StructuredZR::network_pressure(const State& y) const {
  return -rigidity(y[kZeta], y[kPhi]) * (y[0] + y[1] + y[2]) / 3.0;
}

double StructuredZR::extension_rate(const State& y, const Mat3& L) const {
  if (p_.k_extension == 0) return 0.0;
  return at_shear_rate(y, L, 0.0, [&](double g, const Mat3& P, const Coefficients& c) {
    return extension_rate(y, alignment(y, L), g, P, c);
  });
}

double StructuredZR::extension_rate(const State& y, double s, double g, const Mat3& P, const Coefficients& c) const {
  if (p_.k_extension == 0 || !(s < 0) || !(g > 0)) return 0.0;
  const double p_ref = reference_pressure(P, c);
  if (!(p_ref > 0)) return 0.0;
  // The pressure falls at K_e g (-s) whatever it is (a linear, elastic unloading): relative to
  // the pressure the network carries, floored so that an unloaded network stays finite.
  return p_.k_extension * g * (-s) / std::max(network_pressure(y), kPressureFloor * p_ref);
}

double StructuredZR::supported_density(const State& y, const Mat3& L) const {
  if (p_.k_load_opening == 0) return 1.0;
  return at_shear_rate(y, L, 1.0, [&](double, const Mat3& P, const Coefficients& c) {
    return supported_density(y, P, c);
  });
}

double StructuredZR::supported_density(const State& y, const Mat3& P, const Coefficients& c) const {
  if (p_.k_load_opening == 0) return 1.0;
  const double p_ref = reference_pressure(P, c);
  if (!(p_ref > 0)) return 1.0;
  // The rigidity relation p_n / p_ref = h(zeta) = (zeta - zeta_c)/(1 - zeta_c) inverted, with the
  // exponent kappa_u: a network that carries nothing supports zeta_c, the floppy network, so
  // creation can always take it past zeta_c, where it carries load again (with a support below
  // zeta_c a network there could never carry load again).
  const double zc = rigidity_threshold(y[kPhi]);
  const double load = std::min(1.0, std::max(0.0, network_pressure(y)) / p_ref);
  return zc + (1.0 - zc) * std::pow(load, p_.kappa_load);
}

double StructuredZR::load_opening_rate(const State& y, const Mat3& L) const {
  if (p_.k_load_opening == 0) return 0.0;
  return at_shear_rate(y, L, 0.0, [&](double g, const Mat3& P, const Coefficients& c) {
    return load_opening_rate(y, g, P, c);
  });
}

double StructuredZR::load_opening_rate(const State& y, double g, const Mat3& P, const Coefficients& c) const {
  if (p_.k_load_opening == 0 || !(g > 0)) return 0.0;
  // Opening only: a network below what its load supports is rebuilt by creation, not by this.
  return p_.k_load_opening * g * std::max(0.0, y[kZeta] - supported_density(y, P, c));
}

Mat3 StructuredZR::production(double, const Kinematics& k, const Coefficients& c) const {
  return zr_production(k, c);
}

Mat3 StructuredZR::c4_rate_term(double phi, const Kinematics& k, const Mat3& Ldot) const {
  // The split sigma = sp + c4 D keeps sigma continuous in time only with -(dc4/dt) D in the
  // sp equation (as in the ZR law); it belongs to the viscous part, not to the network.
  return constitutive::c4_rate_term(*law_, phi, k, Ldot);
}

double StructuredZR::viscous_factor(const State& y, const Mat3& L) const {
  double v = positive_power(y[kZeta], p_.n_viscous);
  // At rest D = 0 and the viscous part vanishes whatever v is (alignment() = 1 there).
  if (p_.q_alignment != 0) v *= positive_power(0.5 * (1 + alignment(y, L)), p_.q_alignment);
  return p_.v_floor + (1 - p_.v_floor) * v;
}

double StructuredZR::production_factor(const State& y, const Mat3& L) const {
  const double z = positive_power(y[kZeta], p_.n_zeta);
  if (p_.q_production == 0) return z;
  return z * positive_power(0.5 * (1 + alignment(y, L)), p_.q_production);
}

double StructuredZR::rigidity_threshold(double phi) const {
  if (p_.phi_jamming == 0) return p_.zeta_rigid;
  return p_.zeta_rigid / (1.0 + std::exp(-(phi - p_.phi_jamming) / p_.jamming_width));
}

double StructuredZR::collapse_rate(double zeta, double g, double phi) const {
  const double zc = rigidity_threshold(phi);
  if (p_.k_collapse == 0 || !(zeta < zc)) return 0.0;
  return p_.k_collapse * g * std::max(zeta, 0.0) * (1.0 - zeta / zc);
}

double StructuredZR::collapse_rate_derivative(double zeta, double g, double phi) const {
  const double zc = rigidity_threshold(phi);
  if (p_.k_collapse == 0 || !(zeta < zc) || !(zeta > 0)) return 0.0;
  return p_.k_collapse * g * (1.0 - 2.0 * zeta / zc);
}

double StructuredZR::rigidity(double zeta, double phi) const {
  if (p_.zeta_rigid == 0) return 1.0;
  const double zc = rigidity_threshold(phi);
  return std::max(0.0, zeta - zc) / (1.0 - zc);
}

double StructuredZR::rigidity_derivative(double zeta, double phi) const {
  if (p_.zeta_rigid == 0) return 0.0;
  const double zc = rigidity_threshold(phi);
  return zeta > zc ? 1.0 / (1.0 - zc) : 0.0;
}

double StructuredZR::carried_share(double zeta, double phi) const {
  return std::max(rigidity(zeta, phi), kRigidityFloor);
}

Mat3 StructuredZR::stress(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  return rigidity(y[kZeta], y[kPhi]) * from_voigt(y.head<6>()) + viscous_factor(y, L) * law_->evaluate(y[kPhi], k.gamma_eq).c4 * k.D;
}

void StructuredZR::rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const {
  const Kinematics k(L);
  const double phi = y[kPhi], zeta = y[kZeta], g = k.gamma_eq;
  const Coefficients c = law_->evaluate(phi, g);
  const Mat3 S = from_voigt(y.head<6>());
  const Mat3 a = from_voigt(y.segment<6>(kFabric));
  const Mat3 Dd = deviator(k.D);
  const double e = misfit(y, L);
  const double creation = p_.q_creation != 0 ? positive_power(0.5 * (1 + alignment(y, L)), p_.q_creation) : 1.0;
  const Mat3 P = production(phi, k, c);  // the ZR production, once: p_ref and the sp rate
  const double k_d = break_rate(phi) * (g > 0 ? pressure_break_factor(y, P, c) : 1.0);
  const double x = p_.k_extension != 0 ? extension_rate(y, alignment(y, L), g, P, c) : 0.0;
  ydot.resize(state_size());
  ydot[kPhi] = -phi * k.D.trace();
  ydot[kZeta] = p_.k_build * g * creation * (1.0 - zeta) * (1.0 - p_.cooperative + p_.cooperative * zeta) -
                k_d * zeta * e - collapse_rate(zeta, g, phi);
  if (x != 0 && p_.chi_extension != 0) ydot[kZeta] -= p_.chi_extension * x * zeta;
  if (p_.k_load_opening != 0) ydot[kZeta] -= load_opening_rate(y, g, P, c);
  // Only the rate change of c4 is moved into sp (as in the ZR split); the changes of v with
  // the network and the fabric act on sigma directly.
  Mat3 viscous_rate = c4_rate_term(phi, k, Ldot);
  if (p_.n_viscous != 0 || p_.q_alignment != 0) viscous_rate *= viscous_factor(y, L);
  // sigma = h sp + v c4 D: the rate term keeps sigma continuous through h sp, hence / h (with
  // a floor: a network below the rigidity threshold carries none of it).
  if (p_.zeta_rigid != 0) viscous_rate /= carried_share(zeta, phi);
  ydot.head<6>() = to_voigt(spin_terms(S, k.W) - (c.inv_tau() + p_.unloading * k_d * e + x) * S +
                            production_factor(y, L) * P + viscous_rate);
  const double f = fabric_scale(phi);  // the fabric amplitudes at this phi: a_s f, a_c f
  ydot.segment<6>(kFabric) = to_voigt(spin_terms(a, k.W) - p_.beta * (g * a + f * p_.a_s * Dd));
  if (p_.a_renewal > 0 && g > 0) {
    // The measured fabric is a contact average: contacts created at the rate C join it with
    // the fabric of new contacts, -a_c D'/g, as a share C / zeta of the network per unit time.
    const double C = std::max(0.0, p_.k_build * g * creation * (1.0 - zeta) * (1.0 - p_.cooperative + p_.cooperative * zeta));
    const double rho = C / std::max(zeta, kRenewalFloor);
    ydot.segment<6>(kFabric) += to_voigt(rho * (-f * p_.a_renewal / g * Dd - a));
  }
  if (p_.beta_network > 0) {
    const Mat3 an = from_voigt(y.segment<6>(kNetworkFabric));
    ydot.segment<6>(kNetworkFabric) = to_voigt(spin_terms(an, k.W) - p_.beta_network * (g * an + f * p_.a_s * Dd));
  }
}

void StructuredZR::rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const {
  // Central differences where phi enters beyond k_d(phi): the coefficient law or the fabric
  // amplitude (below, f = 1).
  // Central differences too with the pressure's destruction factor (network_break_pressure_exponent)
  // and with a rigidity threshold that depends on phi (network_rigidity_jamming).
  // And with the extension's unloading (network_extension_stiffness) and the opening of unloaded
  // contacts (network_load_opening).
  if (law_->depends_on_phi() || p_.kappa_fabric != 0 || p_.nu_pressure != 0 || p_.phi_jamming != 0 ||
      p_.k_extension != 0 || p_.k_load_opening != 0) {
    Model::rate_jacobian(y, L, Ldot, J);
    return;
  }
  // Everything that depends on the fabric b driving the network goes through the alignment
  // s(b): d/db = d/ds * ds/db, ds/db = -grad(b:D')/(m_b g).
  const Kinematics k(L);
  const double phi = y[kPhi], zeta = y[kZeta], g = k.gamma_eq;
  const Coefficients c = law_->evaluate(phi, g);
  const Mat3 Dd = deviator(k.D);
  const int bi = network_fabric_index();
  const double s = alignment(y, L), e = misfit(y, L);
  // s is clipped to [-1, 1]: no dependence on the fabric beyond (the left derivative at s = 1).
  const double s_raw = raw_alignment(y, L);
  const Eigen::Matrix<double, 1, 6> ds_db =
      g > 0 && std::abs(s_raw) <= 1 ? Eigen::Matrix<double, 1, 6>(-contraction_gradient(Dd) / (network_scale(phi) * g))
                                    : Eigen::Matrix<double, 1, 6>::Zero();
  // The destruction alignment s_d = (1 - w) s + w s_a: its gradients with respect to the
  // driving fabric b and (w > 0) to the measured fabric a.
  const double wc = p_.beta_network > 0 ? p_.w_break_contact : 0.0;
  const Eigen::Matrix<double, 1, 6> dsd_db = (1 - wc) * ds_db;
  const Eigen::Matrix<double, 1, 6> dsd_da =
      wc > 0 && g > 0 && std::abs(raw_contact_alignment(y, L)) <= 1
          ? Eigen::Matrix<double, 1, 6>(-wc * contraction_gradient(Dd) / (m_ * g))
          : Eigen::Matrix<double, 1, 6>::Zero();
  const double x = 0.5 * (1 - break_alignment(y, L));
  const double de_ds = p_.r_break == 1 ? -g : -g * p_.r_break * std::pow(std::abs(x), p_.r_break - 1);
  const double hp = 0.5 * (1 + s);
  const double h_c = p_.q_creation != 0 ? positive_power(hp, p_.q_creation) : 1.0;
  const double dh_c = p_.q_creation != 0 ? 0.5 * positive_power_derivative(hp, p_.q_creation) : 0.0;
  const double G = (1.0 - zeta) * (1.0 - p_.cooperative + p_.cooperative * zeta);
  const double dG = 2 * p_.cooperative - 1 - 2 * p_.cooperative * zeta;
  // v = zeta^m ((1 + s)/2)^q multiplies the -(dc4/dt) D term T.
  const bool variable_viscous = p_.n_viscous != 0 || p_.q_alignment != 0;
  // With a rigidity threshold the c4 term enters sp divided by the carried share h_c(zeta).
  const double hc = carried_share(zeta, phi);  // 1 without network_rigidity
  const Vec6 T = to_voigt(c4_rate_term(phi, k, Ldot)) / hc;
  const double h_v = p_.q_alignment != 0 ? positive_power(hp, p_.q_alignment) : 1.0;
  const double w = 1 - p_.v_floor;  // v = v0 + w zeta^m h_v
  const double dv_dzeta = variable_viscous ? w * positive_power_derivative(zeta, p_.n_viscous) * h_v : 0.0;
  const double dv_ds = variable_viscous && p_.q_alignment != 0
                           ? w * positive_power(zeta, p_.n_viscous) * 0.5 * positive_power_derivative(hp, p_.q_alignment)
                           : 0.0;
  const Vec6 S = y.head<6>();
  const double k_d = break_rate(phi), dk_d_dphi = -p_.kappa_break * k_d;
  J = Eigen::MatrixXd::Zero(state_size(), state_size());
  // The structural stress is lost at u k_d e (u = network_unloading), the network at k_d e.
  const double u = p_.unloading;
  J.topLeftCorner<6, 6>() = corotational_relaxation_operator(k.W, c.inv_tau() + u * k_d * e);
  // Production zeta^n h_p, h_p = ((1 + s)/2)^q_p (1 when q_p = 0).
  const double h_p = p_.q_production != 0 ? positive_power(hp, p_.q_production) : 1.0;
  const Vec6 P = to_voigt(production(phi, k, c));
  J.block<6, 1>(0, kZeta) = positive_power_derivative(zeta, p_.n_zeta) * h_p * P + dv_dzeta * T;
  if (p_.zeta_rigid != 0 && rigidity(zeta, phi) > kRigidityFloor) {
    // d/dzeta of v T0 / h_c is -(h'/h_c) v (T0 / h_c) = -(h'/h_c) v T (above the floor).
    const double v = variable_viscous ? viscous_factor(y, L) : 1.0;
    J.block<6, 1>(0, kZeta) += -(rigidity_derivative(zeta, phi) / hc) * v * T;
  }
  if (p_.q_production != 0)
    J.block<6, 6>(0, bi) += positive_power(zeta, p_.n_zeta) * 0.5 * positive_power_derivative(hp, p_.q_production) * P * ds_db;
  if (wc == 0) {  // one alignment (the arithmetic of the law without w)
    J.block<6, 6>(0, bi) += (-u * k_d * de_ds * S + dv_ds * T) * ds_db;
  } else {
    J.block<6, 6>(0, bi) += -u * k_d * de_ds * S * dsd_db + dv_ds * T * ds_db;
    J.block<6, 6>(0, kFabric) += -u * k_d * de_ds * S * dsd_da;
  }
  J.block<6, 1>(0, kPhi) = -u * dk_d_dphi * e * S;
  J(kPhi, kPhi) = -k.D.trace();
  J(kZeta, kZeta) = p_.k_build * g * h_c * dG - k_d * e - collapse_rate_derivative(zeta, g, phi);
  J(kZeta, kPhi) = -dk_d_dphi * zeta * e;
  if (wc == 0) {
    J.block<1, 6>(kZeta, bi) += (p_.k_build * g * G * dh_c - k_d * zeta * de_ds) * ds_db;
  } else {
    J.block<1, 6>(kZeta, bi) += p_.k_build * g * G * dh_c * ds_db - k_d * zeta * de_ds * dsd_db;
    J.block<1, 6>(kZeta, kFabric) += -k_d * zeta * de_ds * dsd_da;
  }
  J.block<6, 6>(kFabric, kFabric) = corotational_relaxation_operator(k.W, p_.beta * g);
  const double C = p_.k_build * g * h_c * G;
  if (p_.a_renewal > 0 && g > 0 && C > 0) {
    const double zh = std::max(zeta, kRenewalFloor), rho = C / zh;
    const Vec6 target = to_voigt(-p_.a_renewal / g * Dd) - y.segment<6>(kFabric);  // a_new - a
    const double drho_dzeta = p_.k_build * g * h_c * dG / zh - (zeta > kRenewalFloor ? C / (zh * zh) : 0.0);
    const double drho_ds = p_.k_build * g * G * dh_c / zh;
    J.block<6, 6>(kFabric, kFabric) -= rho * Eigen::Matrix<double, 6, 6>::Identity();
    J.block<6, 1>(kFabric, kZeta) += drho_dzeta * target;
    J.block<6, 6>(kFabric, bi) += drho_ds * target * ds_db;
  }
  if (p_.beta_network > 0)
    J.block<6, 6>(kNetworkFabric, kNetworkFabric) = corotational_relaxation_operator(k.W, p_.beta_network * g);
}

Mat3 StructuredZR::steady_fabric(const Mat3& L, double phi) const { return steady_fabric_of_rate(L, phi, p_.beta); }

Mat3 StructuredZR::steady_fabric_of_rate(const Mat3& L, double phi, double beta) const {
  const Kinematics k(L);
  if (!(k.gamma_eq > 0)) return Mat3::Zero();
  const Eigen::Matrix<double, 6, 6> A = corotational_relaxation_operator(k.W, beta * k.gamma_eq);
  return from_voigt(A.fullPivLu().solve(to_voigt(beta * fabric_scale(phi) * p_.a_s * deviator(k.D))));
}

State StructuredZR::steady_state(const Mat3& L, double phi) const {
  const Kinematics k(L);
  const Coefficients c = law_->evaluate(phi, k.gamma_eq);
  State y = rest_state(phi);
  // With network_break_pressure_exponent the destruction rate depends on the structural
  // pressure the network carries: a fixed point of (zeta, sp) in that factor (one pass otherwise; in
  // steady simple shear e = 0 and it does not enter).
  double pf = 1;
  for (int outer = 0;; ++outer) {
    const double k_d = break_rate(phi) * pf;
    double zeta = p_.zeta_rest, e = 0;
    if (k.gamma_eq > 0) {
      const double g = k.gamma_eq;
      const Mat3 Dd = deviator(k.D);
      y.segment<6>(kFabric) = to_voigt(steady_fabric(L, phi));
      if (p_.beta_network > 0) y.segment<6>(kNetworkFabric) = to_voigt(steady_fabric_of_rate(L, phi, p_.beta_network));
      // With fabric renewal the measured fabric depends on the creation rate, hence on zeta:
      // a fixed point (in simple shear zeta = 1, nothing is created and one pass is exact).
      for (int it = 0; it < (p_.a_renewal > 0 ? 200 : 1); ++it) {
        e = misfit(y, L);
        const double creation = p_.q_creation != 0 ? positive_power(0.5 * (1 + alignment(y, L)), p_.q_creation) : 1.0;
        // k_b g h (1 - z)(1 - c + c z) = k_d e z: A c z^2 + (k_d e - A (2c - 1)) z - A (1 - c) = 0.
        const double A = p_.k_build * g * creation, cc = p_.cooperative, b = k_d * e - A * (2 * cc - 1);
        const double previous = zeta;
        if (cc > 0) {
          const double disc = b * b + 4 * A * cc * A * (1 - cc);
          // The positive root (1 at e = 0), in the cancellation-free form for c < 1; at c = 1 the
          // equation is A z^2 + b z = 0.
          zeta = cc < 1 ? 2 * A * (1 - cc) / (b + std::sqrt(disc)) : std::max(0.0, -b / (A * cc));
        } else {
          zeta = A / (A + k_d * e);
        }
        const double zc = rigidity_threshold(phi);
        if (p_.k_collapse > 0 && zeta < zc) {
          // Below rigidity the collapse joins the destruction: the largest root of
          // F(z) = A (1 - z)(1 - c + c z) - k_d e z - k_f g z (1 - z/zeta_c) below zeta_c (F(zeta_c) < 0
          // because the root without the collapse lies below it; F(0) = A (1 - c) >= 0).
          const auto F = [&](double z) { return A * (1 - z) * (1 - cc + cc * z) - k_d * e * z - collapse_rate(z, g, phi); };
          double hi = zc, lo = hi;
          constexpr int kScan = 1000;
          for (int i = 1; i <= kScan && F(lo) < 0; ++i) lo = zc * (1.0 - double(i) / kScan);
          for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) (F(0.5 * (lo + hi)) >= 0 ? lo : hi) = 0.5 * (lo + hi);
          zeta = lo;
        }
        if (p_.a_renewal == 0 || (it > 0 && std::abs(zeta - previous) < 1e-15)) break;
        const double C = std::max(0.0, A * (1 - zeta) * (1 - cc + cc * zeta));
        const double rho = C / std::max(zeta, kRenewalFloor);
        const Eigen::Matrix<double, 6, 6> M = corotational_relaxation_operator(k.W, p_.beta * g + rho);
        y.segment<6>(kFabric) =
            M.fullPivLu().solve(to_voigt(fabric_scale(phi) * (p_.beta * p_.a_s + rho * p_.a_renewal / g) * Dd));
      }
    }
    y[kZeta] = zeta;
    const double r = c.inv_tau() + p_.unloading * k_d * e;
    if (!(r > 0)) throw NumericalError("no steady state: no relaxation of the structural stress");
    const Eigen::Matrix<double, 6, 6> A6 = corotational_relaxation_operator(k.W, r);
    y.head<6>() = A6.fullPivLu().solve(-to_voigt(production_factor(y, L) * production(phi, k, c)));
    // The steady fabric of a flow is aligned with it (s > 0): the extension's unloading does not
    // enter; a flow whose steady fabric were anti-aligned has no steady state computed here.
    if (extension_rate(y, L) != 0)
      throw NumericalError("structured_zr: no steady state with network_extension_stiffness in a flow whose steady "
                           "fabric points along its extension (alignment < 0)");
    // In the steady flows this computes the network carries what its density needs (simple shear:
    // p_n = p_ref and zeta = 1, to rounding); a flow whose fixed point it were not is refused.
    if (p_.k_load_opening != 0 && load_opening_rate(y, L) > 1e-9 * p_.k_load_opening * k.gamma_eq)
      throw NumericalError("structured_zr: no steady state with network_load_opening in a flow whose steady network "
                           "holds more contacts than its load supports (zeta " + std::to_string(y[kZeta]) +
                           " > " + std::to_string(supported_density(y, L)) + ")");
    if (p_.nu_pressure == 0) return y;
    const double F_next = pressure_break_factor(y, L);
    if (std::abs(F_next - pf) <= 1e-13 * pf) return y;
    if (outer == 500)
      throw NumericalError("structured_zr: no steady state with network_break_pressure_exponent: the destruction "
                           "factor of the pressure does not settle (last " + std::to_string(pf) + " -> " + std::to_string(F_next) + ")");
    pf = F_next;
  }
}

void StructuredZR::jump(State& y, const Mat3& L_before, const Mat3& L_after) const {
  // sp, zeta and a are continuous; sigma = sp + v c4 D jumps with D and with v (the alignment
  // s flips sign with D). As in the ZR law the viscous part after the jump uses c4(before).
  const Kinematics kb(L_before), ka(L_after);
  const double c4b = law_->evaluate(y[kPhi], kb.gamma_eq).c4;
  const double c4a = law_->evaluate(y[kPhi], ka.gamma_eq).c4;
  if (c4b != c4a) y.head<6>() += viscous_factor(y, L_after) * (c4b - c4a) * to_voigt(ka.D) / carried_share(y[kZeta], y[kPhi]);
}

StructureParameters structure_parameters(const ParameterValues& v) {
  StructureParameters p;
  p.beta = v.real("fabric_rate");
  p.a_s = v.real("fabric_amplitude");
  p.k_build = v.real("network_build");
  p.k_break = v.real("network_break");
  p.n_zeta = v.real("network_exponent");
  p.zeta_rest = v.real("network_rest");
  p.n_viscous = v.real("network_viscous");
  p.cooperative = v.real("network_cooperative");
  p.q_alignment = v.real("network_alignment");
  p.beta_network = v.real("network_fabric_rate");
  p.q_creation = v.real("network_creation_alignment");
  p.r_break = v.real("network_break_exponent");
  p.v_floor = v.real("network_viscous_floor");
  p.a_renewal = v.real("fabric_renewal");
  p.kappa_break = v.real("network_break_phi_slope");
  p.phi_break = v.real("network_break_phi_reference");
  p.kappa_fabric = v.real("fabric_amplitude_phi_slope");
  p.w_break_contact = v.real("network_break_contact");
  p.q_production = v.real("network_load_alignment");
  p.unloading = v.real("network_unloading");
  p.zeta_rigid = v.real("network_rigidity");
  p.k_collapse = v.real("network_collapse");
  p.nu_pressure = v.real("network_break_pressure_exponent");
  p.phi_jamming = v.real("network_rigidity_jamming");
  p.jamming_width = v.real("network_rigidity_jamming_width");
  p.k_extension = v.real("network_extension_stiffness");
  p.chi_extension = v.real("network_extension_opening");
  p.k_load_opening = v.real("network_load_opening");
  p.kappa_load = v.real("network_load_exponent");
  return p;
}

namespace {
std::vector<ParameterSpec> structure_parameter_specs() {
  using K = PatternKind;
  return {
      {"fabric_rate", "20", K::Double, 0, 1e300, "",
       "structured_zr: beta, relaxation of the fabric deviator per unit strain [-]"},
      {"fabric_amplitude", "0.1", K::Double, 0, 1.1547005383792517, "",
       "structured_zr: a_s, steady fabric deviator ~ -a_s dev(D)/gamma_eq [-]"},
      {"network_build", "2", K::Double, 0, 1e300, "",
       "structured_zr: k_b, creation of contacts per unit strain, dzeta/dt = k_b g (1 - zeta) - ... [-]"},
      {"network_break", "5", K::Double, 0, 1e300, "",
       "structured_zr: k_d, destruction of contacts and of their stress per unit strain and misfit [-]"},
      {"network_exponent", "1", K::Double, 0, 8, "",
       "structured_zr: n, stress production scales as zeta^n [-]"},
      {"network_rest", "1", K::Double, 0, 1e300, "",
       "structured_zr: zeta of the rest state = Z(0)/Z_ss of the start-up packing [-]"},
      {"network_viscous", "0", K::Double, 0, 8, "",
       "structured_zr: m, viscous part zeta^m c4 D (0: the ZR c4 D, independent of the network) [-]"},
      {"network_cooperative", "0", K::Double, 0, 1, "",
       "structured_zr: c, creation k_b g (1 - zeta)(1 - c + c zeta): 0 linear, 1 logistic (needs a network) [-]"},
      {"network_alignment", "0", K::Double, 0, 16, "",
       "structured_zr: q, viscous part zeta^m ((1 + s)/2)^q c4 D, s = fabric alignment with the compression (1 steady, -1 "
       "just after a reversal) [-]"},
      {"network_fabric_rate", "0", K::Double, 0, 1e300, "",
       "structured_zr: beta_n > 0 adds a load-bearing fabric of this rate that drives the alignment s (0: the measured "
       "fabric does) [-]"},
      {"network_creation_alignment", "0", K::Double, 0, 16, "",
       "structured_zr: q_c, creation of contacts scales as ((1 + s)/2)^q_c (0: independent of the alignment) [-]"},
      {"fabric_renewal", "0", K::Double, 0, 1.1547005383792517, "",
       "structured_zr: a_c > 0, contacts created at rate C join the measured fabric with -a_c dev(D)/gamma_eq at the "
       "rate C / zeta (its overshoot after a reversal, when few contacts are left) [-]"},
      {"network_viscous_floor", "0", K::Double, 0, 0.999, "",
       "structured_zr: v0, share of the viscous part c4 D left when the network is gone, v = v0 + (1 - v0) zeta^m "
       "((1 + s)/2)^q (keeps Couette flows well posed after a reversal) [-]"},
      {"network_break_exponent", "1", K::Double, 1, 8, "",
       "structured_zr: r, misfit e = 2 g ((1 - s)/2)^r that destroys contacts (1: g (1 - s); larger r spares an "
       "isotropic network and destroys an anti-aligned one) [-]"},
      {"network_break_phi_slope", "0", K::Double, -1000, 1000, "",
       "structured_zr: kappa, destruction across states k_d(phi) = k_d exp(-kappa (phi - phi_ref)) (> 0: a denser "
       "packing opens fewer contacts; 0: the same k_d at every phi) [-]"},
      {"network_break_phi_reference", "0.6", K::Double, 0.01, 0.74, "",
       "structured_zr: phi_ref, the volume fraction at which k_d(phi) = network_break and the fabric amplitudes are "
       "fabric_amplitude and fabric_renewal [-]"},
      // |lambda| <= 200: f stays a normal number over every phi and phi_ref (e^146 at most).
      {"fabric_amplitude_phi_slope", "0", K::Double, -200, 200, "",
       "structured_zr: lambda, fabric amplitudes across states a_s(phi) = a_s f, a_c(phi) = a_c f, f = exp(-lambda (phi "
       "- phi_ref)), held where the larger reaches 2/sqrt 3 (> 0: a looser packing has a more anisotropic fabric; 0: "
       "the same amplitude at every phi) [-]"},
      {"network_load_alignment", "0", K::Double, 0, 16, "",
       "structured_zr: q_p, production of the structural stress zeta^n ((1 + s)/2)^q_p, s the alignment of the fabric "
       "that drives the network (0: zeta^n; > 0: contacts carry load as their fabric is aligned with the compression) "
       "[-]"},
      {"network_rigidity", "0", K::Double, 0, 0.99, "",
       "structured_zr: zeta_c > 0, the structural stress is carried by the network above this density only, sigma = "
       "max(0, zeta - zeta_c)/(1 - zeta_c) sp + v c4 D (a packing below rigidity carries no load; 0: sigma = sp + v c4 "
       "D) [-]"},
      {"network_rigidity_jamming", "0", K::Double, 0, 0.74, "",
       "structured_zr: phi_J > 0, the rigidity threshold across states zeta_c(phi) = zeta_c / (1 + exp(-(phi - "
       "phi_J)/w)): below jamming the stress of a sheared packing is carried by transient contacts in proportion to "
       "their number, above it by a network above zeta_c (needs network_rigidity > 0; 0: zeta_c at every phi) [-]"},
      {"network_rigidity_jamming_width", "0.005", K::Double, 1e-6, 1, "",
       "structured_zr: w, the width in phi of the rigidity threshold's rise about network_rigidity_jamming [-]"},
      {"network_collapse", "0", K::Double, 0, 1e4, "",
       "structured_zr: k_f, below the rigidity threshold zeta_c the network collapses, its contacts opening at k_f g "
       "zeta (1 - zeta/zeta_c) on top of the misfit's destruction (a floppy packing cannot hold its contacts under "
       "shear; needs network_rigidity > 0; 0: no collapse) [-]"},
      {"network_break_pressure_exponent", "0", K::Double, 0, 8, "",
       "structured_zr: nu > 0, contacts and their stress are destroyed at k_d (p_ref/p_n)^nu: p_n the pressure the "
       "network carries, p_ref the ZR law's steady structural pressure at the same phi and rate (a contact opens "
       "after an extension of the order of its overlap, which scales with its load; 1 in steady simple shear; p_n "
       "floored at 0.01 p_ref; 0: the law without it) [-]"},
      {"network_extension_stiffness", "0", K::Double, 0, 1e300, "",
       "structured_zr: K_e > 0 [stress], where the fabric that carries the load points along the extension (alignment "
       "s < 0, a turn past 90 degrees) the network's pressure falls at K_e g (-s), its structural stress at the "
       "relative rate K_e g (-s)/p_n (elastic unloading of stretched contacts; by the stress-force-fabric relation K_e "
       "= Z phi k_n m/(pi d), m = -a:D'/g of the steady fabric: a constant of the DEM's steady shear; 0: the law "
       "without it)"},
      {"network_extension_opening", "0", K::Double, 0, 1, "",
       "structured_zr: chi, the network density loses chi times the relative rate x of network_extension_stiffness "
       "(stretched contacts open as their forces reach zero; the stretched ones are the half of the directions with "
       "n.D.n > 0 near isotropy: 1/2 a priori; 0: zeta does not follow) [-]"},
      {"network_load_opening", "0", K::Double, 0, 1e4, "",
       "structured_zr: k_u > 0, contacts the network's load does not support open at k_u g (zeta - Psi) where zeta > "
       "Psi = zeta_c + (1 - zeta_c) min(1, p_n/p_ref)^kappa_u, p_n and p_ref as for network_break_pressure_exponent, "
       "zeta_c the rigidity threshold (0 without one; a network that carries nothing supports zeta_c) (the DEM's "
       "coordination number follows its pressure by one relation on start-ups and after every turn; 0 in steady "
       "simple shear; 0: the law without it) [-]"},
      {"network_load_exponent", "0.1", K::Double, 1e-6, 8, "",
       "structured_zr: kappa_u, the network density a load supports, Psi = zeta_c + (1 - zeta_c) (p_n/p_ref)^kappa_u (the DEM near "
       "jamming: ~0.1 at phi 0.60; used with network_load_opening > 0) [-]"},
      {"network_unloading", "1", K::Double, 0, 64, "",
       "structured_zr: u, the structural stress is lost at u k_d e while the network is at k_d e (1: a destroyed "
       "contact takes its share of the stress; > 1: the network unloads faster than it loses contacts, as a packing "
       "near jamming does) [-]"},
      {"network_break_contact", "0", K::Double, 0, 1, "",
       "structured_zr: w, share of the measured contact fabric in the alignment that destroys contacts and their "
       "stress, s_d = (1 - w) s_n + w s_a (needs network_fabric_rate > 0; 0: the load-bearing fabric alone; 1: "
       "contacts open as the contact fabric turns, creation still waits for the load-bearing fabric) [-]"},
  };
}
}  // namespace

GRAINFLOW_REGISTER(Model, "structured_zr",
                   "ZR law with network density and fabric as internal state (docs/structure.md)",
                   structure_parameter_specs(), [](const ParameterValues& v) {
                     return std::unique_ptr<Model>(
                         new StructuredZR(create_coefficient_law(v), structure_parameters(v)));
                   })

}  // namespace grainflow::constitutive

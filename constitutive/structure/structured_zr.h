// `structured_zr`: the Zhang-Rauenzahn law (docs/model.md, Zhang-Rauenzahn law) with the contact network as
// internal state (issue #7; derivation and limits in docs/structure.md).
//
// State: y[0..5] structural stress sigma_p, y[6] phi, y[7] network density zeta = Z / Z_ss
// (Z_ss the coordination number of steady simple shear), y[8..13] fabric deviator
// a = A - tr(A)/3 I (Voigt xx yy zz xy xz yz; traceless is preserved by the evolution).
//
// With D' = dev D, g = gamma_eq = sqrt(2 D:D), r = 1/tau(phi, g), c_i = c_i(phi, g):
//
//   fabric   D_J a/Dt     = -beta (g a + a_s D')                      (Jaumann, relaxes to -a_s D'/g)
//            + rho (-a_c D'/g - a),  rho = creation / max(zeta, 0.01)   (fabric_renewal a_c, 0 = off)
//   (with network_fabric_rate beta_n > 0 a second fabric a_n, y[14..19], of the load-bearing
//   contacts obeys the same equation with beta_n and drives s, e and the creation; the
//   measured fabric a is then an observable only)
//   misfit   e            = g (1 - s),  s = clamp(-a:D'/(m g), -1, 1),  m = a_s beta^2 / (2 (1 + beta^2))
//   (fabric_amplitude_phi_slope lambda != 0: a_s, a_c and m times f(phi) = exp(-lambda (phi - phi_ref)))
//            (with a_n and network_break_contact w > 0: s_d = (1 - w) s_n + w s_a in e only)
//   network  dzeta/dt     = k_b g (1 - zeta) (1 - c + c zeta) ((1 + s)/2)^q_c - k_d zeta e   (c = q_c = 0 by default)
//            (network_collapse k_f > 0: also - k_f g zeta (1 - zeta/zeta_c) below zeta_c = network_rigidity)
//   stress   D_J sp/Dt    = -(r + k_d e) sp + zeta^n [c1 I + (c2 - c4 r) D + c3 D.D] - v (dc4/dt) D
//            (network_load_alignment q_p > 0: zeta^n ((1 + s)/2)^q_p in place of zeta^n)
//            sigma        = sp + v c4 D,   v = zeta^m ((1 + s)/2)^q, dphi/dt = -phi tr D
// The viscous part v c4 D is carried by the network: v = zeta^m ((1 + s)/2)^q with s the
// alignment below (m = q = 0 by default: v = 1, the ZR c4 D). It follows zeta and s at once:
// when the network collapses or the fabric points the wrong way, so does the viscous stress.
//
// e = g (1 - s) with s = -a:D'/(m g) the alignment of the fabric with the compression axes,
// normalised so that s = 1 in steady simple shear at any rate (there a:D' = -m g exactly).
// Steady simple shear therefore has zeta = 1, e = 0 and gives the ZR stress. After a
// reversal s = -1: e = 2g destroys contacts (rate 2 k_d g) and the stress they carry, until
// the fabric has turned (strain ~ 1/beta); the network rebuilds over a strain ~ 1/k_b.
// At rest (D = 0) a, zeta and e are frozen and the stress follows the law at gamma_min.
// Every term is built from D, W and the state only, so the law is objective.
// Domain (kept by construction): s in [-1, 1] so e in [0, 2 g] and the relaxation rate of sp
// is at least the ZR one; zeta >= 0 (destruction is proportional to zeta, creation >= 0 at
// zeta = 0); |a| <= sqrt(2/3) (relaxation towards targets inside that ball).
#pragma once

#include <memory>

#include "constitutive/coefficient_law.h"
#include "constitutive/model.h"

namespace grainflow::constitutive {

struct StructureParameters {
  double beta = 20.0;      // fabric rate per unit strain [-]
  double a_s = 0.1;        // fabric amplitude: steady a ~ -a_s D'/g [-]
  double k_build = 2.0;    // network creation per unit strain [-]
  double k_break = 5.0;    // network destruction per unit strain and unit misfit [-]
  double n_zeta = 1.0;     // production scales as zeta^n [-]
  double zeta_rest = 1.0;  // network density of the rest state (start-up packing) [-]
  double n_viscous = 0.0;  // viscous part zeta^m c4 D (0: the ZR c4 D, not network-borne) [-]
  double cooperative = 0.0;  // creation k_b g (1 - zeta) (1 - c + c zeta): c = 0 linear, 1 logistic [-]
  double q_alignment = 0.0;  // viscous part scales as ((1 + s)/2)^q, s the fabric alignment [-]
  double beta_network = 0.0;  // > 0: a second, load-bearing fabric with this rate drives s (0: the measured one) [-]
  double q_creation = 0.0;    // creation scales as ((1 + s)/2)^q_c [-]
  double a_renewal = 0.0;     // > 0: new contacts bring the fabric -a_c D'/g at the creation rate / zeta [-]
  double v_floor = 0.0;       // viscous share left when the network is gone: v = v0 + (1 - v0) zeta^m h^q [-]
  double r_break = 1.0;       // misfit e = 2 g ((1 - s)/2)^r: r > 1 spares an isotropic network (s = 0) [-]
  // Destruction across states: k_d(phi) = k_d exp(-kappa (phi - phi_ref)); kappa > 0: a denser
  // packing has less room to open its contacts (docs/structure.md).
  double kappa_break = 0.0;   // [-]
  double phi_break = 0.6;     // phi_ref, the reference volume fraction of both phi dependences [-]
  // Fabric amplitude across states: every fabric target (steady, load-bearing, renewal) scales
  // with f(phi) = exp(-lambda (phi - phi_ref)), held so that the targets stay inside the
  // fabric domain: the DEM's steady |dev A| is 0.14 / 0.071 / 0.057 at phi 0.58 / 0.60 / 0.62
  // (a looser packing carries its load on fewer, more aligned contacts; docs/structure.md).
  double kappa_fabric = 0.0;  // lambda; 0: one amplitude at every phi [-]
  // Share w of the measured contact fabric in the alignment that destroys contacts and their
  // stress, s_d = (1 - w) s_n + w s_a (only with a load-bearing fabric, beta_n > 0): the
  // contacts along the old compression axis open as the contact fabric turns, while creation
  // and the viscous part still wait for the slow load-bearing fabric (docs/structure.md).
  double w_break_contact = 0.0;  // 0: s_n alone (the law without it) [-]
  // Production of the structural stress zeta^n ((1 + s)/2)^q_p: the contacts carry load in
  // proportion to how their (load-bearing) fabric is aligned with the compression, the
  // fabric factor of the stress-force-fabric relation (docs/structure.md).
  double q_production = 0.0;  // 0: zeta^n alone (the law without it) [-]
  // The structural stress is lost at u k_d e while contacts are destroyed at k_d e: u = 1, a
  // destroyed contact takes its share of the stress with it; u > 1, the network unloads
  // faster than it loses contacts (near jamming the stress is a steep function of Z: the DEM
  // at phi = 0.6 keeps 92 % of its contacts and 53 % of its pressure after a 90-degree turn).
  double unloading = 1.0;  // [-]
  // Rigidity threshold zeta_c: sigma = h(zeta) sp + v c4 D, h = max(0, zeta - zeta_c)/(1 -
  // zeta_c): the network carries the structural stress only above zeta_c (near jamming the
  // DEM's pressure follows max(0, Z/Z_ss - 0.83)/0.17 at the minima of every protocol and
  // state); 0: h = 1, the law without it.
  double zeta_rigid = 0.0;  // [-]
  // Collapse of a floppy network k_f: below the rigidity threshold the packing cannot hold
  // its contacts under shear; they open at k_f g zeta (1 - zeta/zeta_c) on top of the
  // misfit's destruction, whatever the alignment (the DEM's unjammed phi = 0.58 loses 30-64 %
  // of its contacts within a strain of 0.02 after turns by 45-90 degrees; docs/structure.md,
  // "Why k_f"). Needs zeta_c > 0; 0: the law without it. Fitted on the allowed protocols it is
  // undetermined (the fitted law's network stays above zeta_c): opt-in.
  double k_collapse = 0.0;  // [-]
  // Destruction by the load the network carries, k_d (p_ref/p_n)^nu: a contact opens after
  // an extension of the order of its overlap, and the overlap scales with the force it carries.
  // p_n = -h(zeta) tr(sp)/3 is the network's pressure, p_ref = -tr(sp_ZR)/3 = -tau tr(P)/3 the
  // ZR law's steady structural pressure at the same phi and rate (so the factor is 1 in steady
  // simple shear); p_n is floored at kPressureFloor p_ref. As a turn unloads the network its
  // contacts open faster: the unloading feeds itself (docs/structure.md, "Why nu"). 0: the law
  // without it.
  double nu_pressure = 0.0;  // [-]
  // Rigidity across states: zeta_c(phi) = zeta_c / (1 + exp(-(phi - phi_J)/w)). Below jamming
  // phi_J a sheared packing has no rigid network, its stress is carried by transient contacts in
  // proportion to their number (the DEM at phi 0.58: p/p_ss follows Z/Z_ss down to 0.36 after
  // turns, zeta_c ~ 0.1); above it the network carries load only above zeta_c (0.84-0.91 at
  // 0.60 and 0.62; docs/structure.md, "Why phi_J"). phi_J = 0: zeta_c at every phi.
  double phi_jamming = 0.0;    // [-]
  double jamming_width = 0.005;  // w [-]
  // Elastic unloading of a network stretched along its own fabric (network_extension_stiffness
  // K_e, a stress): where the fabric that carries the load points along the extension of the
  // current flow (s < 0: a turn past 90 degrees), its contacts are stretched and their forces
  // fall at the contact stiffness, which nothing balances. By the stress-force-fabric relation
  // the affine rate of the network's pressure is dp/dt = (Z phi k_n / (pi d)) (-a:D') = K_e g s,
  // K_e = Z phi k_n m_DEM / (pi d) (m_DEM = -a:D'/g of the DEM's steady fabric), a constant of
  // the contacts that the DEM's steady shear gives without any turn. The structural stress then
  // loses the relative rate K_e g (-s) / p_n (p_n floored as for nu), a linear unloading of the
  // pressure. The number of contacts is not tied to it (the pressure's fall is the net of the
  // stretched contacts unloading and the compressed ones loading; the DEM at phi 0.60 keeps 92 %
  // of its contacts and 50 % of its pressure after a 90-degree turn): with nu > 0 the network
  // opens as it unloads. For s >= 0 it is zero, so no fitted protocol sees it (docs/structure.md,
  // "Why K_e"). 0: the law without it.
  double k_extension = 0.0;  // [stress]
  // Share chi of that relative rate at which the contacts open (network_extension_opening): a
  // contact opens when its force reaches zero, and with forces spread as exp(-f/<f>) the stretched
  // contacts open at the relative rate their forces fall, x; the stretched ones are the half of
  // the directions with n.D.n > 0 for a fabric near isotropy: chi = 1/2 a priori (docs/structure.md,
  // "Why K_e"). 0: the network density does not follow (only with nu > 0).
  double chi_extension = 0.0;  // [-]
  // Contacts that carry no load open (network_load_opening k_u, network_load_exponent kappa_u).
  // In the DEM the coordination number follows the pressure the network carries by one
  // relation per state, Z/Z_ss ~ (p/p_ss)^kappa_u (kappa_u ~ 0.1 at phi 0.60), on the start-up
  // from an unjammed packing and on the rebuild after every turn alike, whatever the turn
  // (examples/structure/turn_response.py; docs/structure.md, "Why k_u"). Where the network holds
  // more contacts than its load supports, zeta > Psi = zeta_c + (1 - zeta_c) min(1, p_n/p_ref)^kappa_u
  // (p_n, p_ref as for nu; zeta_c the rigidity threshold, 0 without one: the rigidity relation
  // p_n/p_ref = (zeta - zeta_c)/(1 - zeta_c) inverted with an exponent), they open at
  // k_u g (zeta - Psi); none are created by it. In steady simple shear p_n = p_ref and zeta = 1:
  // zero. The start-ups and the turns up to 90 degrees, which unload the network by up to half
  // at phi 0.60, are the fitted protocols that see it; a turn past 90 degrees that unloads it
  // further loses its contacts through the same relation, but never below zeta_c (fitted with a
  // rigidity threshold kappa_u came out undetermined; examples/structure/README.md).
  // 0: the law without it.
  double k_load_opening = 0.0;  // [-]
  double kappa_load = 0.1;      // [-]
};

class StructuredZR final : public Model {
 public:
  static constexpr int kZeta = 7;
  static constexpr int kFabric = 8;
  static constexpr int kNetworkFabric = 14;  // present when network_fabric_rate > 0
  static constexpr double kRenewalFloor = 0.01;  // zeta below which new contacts make the whole fabric

  StructuredZR(std::unique_ptr<CoefficientLaw> law, const StructureParameters& p);

  std::string name() const override { return "structured_zr"; }
  int state_size() const override { return p_.beta_network > 0 ? 20 : 14; }
  std::vector<std::string> state_names() const override;
  State rest_state(double phi) const override;
  State steady_state(const Mat3& L, double phi) const override;
  Mat3 stress(const State& y, const Mat3& L) const override;
  void rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const override;
  void rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const override;
  void jump(State& y, const Mat3& L_before, const Mat3& L_after) const override;

  const CoefficientLaw& law() const { return *law_; }
  /// k_d at the volume fraction phi (network_break, network_break_phi_slope).
  double break_rate(double phi) const;
  /// (p_ref/max(p_n, kPressureFloor p_ref))^nu (network_break_pressure_exponent): how much faster
  /// the network loses contacts and their stress when it carries less than the ZR law's steady
  /// structural pressure at this phi and rate; 1 when nu = 0, at rest, or where the ZR
  /// production is not compressive (p_ref <= 0).
  double pressure_break_factor(const State& y, const Mat3& L) const;
  static constexpr double kPressureFloor = 0.01;
  /// K_e g max(0, -s) / max(p_n, kPressureFloor p_ref) (network_extension_stiffness): the
  /// relative rate at which a network stretched along its fabric loses its structural stress;
  /// 0 when K_e = 0, s >= 0, at rest, or where the ZR production is not compressive.
  double extension_rate(const State& y, const Mat3& L) const;
  /// k_u g max(0, zeta - Psi), Psi = zeta_c + (1 - zeta_c) min(1, max(0, p_n) / p_ref)^kappa_u
  /// (network_load_opening): the rate at which the contacts the network's load does not support
  /// open; 0 when k_u = 0, at rest, or where the ZR production is not compressive.
  double load_opening_rate(const State& y, const Mat3& L) const;
  /// Psi, the network density the load p_n supports (1 when k_u = 0 or p_ref <= 0).
  double supported_density(const State& y, const Mat3& L) const;
  const StructureParameters& parameters() const { return p_; }
  /// f(phi) = exp(-lambda (phi - phi_ref)) (fabric_amplitude_phi_slope), at most the factor
  /// that takes the larger of a_s, a_c to 2/sqrt 3; 1 when lambda = 0.
  double fabric_scale(double phi) const;
  /// m: -a:D'/g of the steady fabric in simple shear at phi (the normalisation of the alignment).
  double alignment_scale(double phi) const { return m_ * fabric_scale(phi); }
  /// The misfit e = 2 g ((1 - s_d)/2)^r (r = 1: g (1 - s_d)) at state y under L, s_d the
  /// destruction alignment (break_alignment): in [0, 2 g] because s_d is (0 in steady simple
  /// shear and at rest).
  double misfit(const State& y, const Mat3& L) const;
  /// s_d = (1 - w) s_n + w s_a, the alignment that destroys contacts: s_n of the fabric that
  /// drives the network (alignment()), s_a of the measured contact fabric, w =
  /// network_break_contact (0: s_d = alignment(), exactly).
  double break_alignment(const State& y, const Mat3& L) const;
  /// s = -a:D'/(m g) of the fabric that drives the network (the load-bearing one when
  /// network_fabric_rate > 0, else the measured one), clipped to [-1, 1]; 1 at rest. A
  /// fabric more aligned with the compression than the steady one of simple shear (a
  /// measured fabric larger than the steady magnitude, or a flow with less vorticity) is
  /// aligned, s = 1: unclipped, s > 1 would make the misfit negative, destruction creation
  /// and the stress relaxation rate negative (docs/structure.md, "Domain").
  double alignment(const State& y, const Mat3& L) const;
  /// -b:D'/(m_b g) before the clipping (1 at rest): what the fabric says.
  double raw_alignment(const State& y, const Mat3& L) const;
  /// The same for the measured contact fabric a (-a:D'/(m g), 1 at rest) and clipped.
  double raw_contact_alignment(const State& y, const Mat3& L) const;
  double contact_alignment(const State& y, const Mat3& L) const;
  /// Largest |dev A| of a unit-trace fabric A = <n n> (all contacts along one direction):
  /// sqrt(2/3). The fabric targets -a_s D'/g, -a_c D'/g stay inside when a_s, a_c <= 2/sqrt 3.
  static constexpr double kFabricBound = 0.81649658092772603;
  /// Throws NumericalError naming the variable, its value and `where` (the run and the time)
  /// when y is outside the law's domain: zeta < 0 or a fabric beyond kFabricBound (beyond
  /// integration error: 1e-6). The law keeps exact solutions inside by construction.
  void check_admissible(const State& y, const std::string& where) const;
  /// v = v0 + (1 - v0) zeta^m ((1 + s)/2)^q: the share of the ZR viscous part c4 D (1 in
  /// steady simple shear and whenever m = q = 0). v0 > 0 keeps the flow problem well posed
  /// when the network is gone (without it the shear stress stops depending on the rate).
  double viscous_factor(const State& y, const Mat3& L) const;
  /// h(zeta) = max(0, zeta - zeta_c(phi))/(1 - zeta_c(phi)), the share of sp the network carries (1
  /// without network_rigidity); its derivative; and max(h, kRigidityFloor), the share the c4
  /// split divides by (below the floor sigma is not kept continuous through c4 changes: the
  /// network carries almost nothing then).
  double rigidity(double zeta, double phi) const;
  double rigidity_derivative(double zeta, double phi) const;
  double carried_share(double zeta, double phi) const;
  /// zeta_c(phi): network_rigidity, scaled by the logistic of network_rigidity_jamming (phi_J,
  /// width network_rigidity_jamming_width) when phi_J > 0.
  double rigidity_threshold(double phi) const;
  static constexpr double kRigidityFloor = 0.05;
  /// zeta^n ((1 + s)/2)^q_p: the share of the ZR production the network makes (zeta^n when q_p = 0).
  double production_factor(const State& y, const Mat3& L) const;
  /// k_f g zeta (1 - zeta/zeta_c) below zeta_c, else 0: the rate at which a floppy network
  /// loses contacts under the shear rate g (network_collapse), and its derivative in zeta.
  double collapse_rate(double zeta, double g, double phi) const;
  double collapse_rate_derivative(double zeta, double g, double phi) const;
  /// The steady fabric under L at phi (zero at rest).
  Mat3 steady_fabric(const Mat3& L, double phi) const;

 private:
  /// c1 I + (c2 - c4 r) D + c3 D.D (the network-borne production) and the c4 rate term.
  Mat3 production(double phi, const Kinematics& k, const Coefficients& c) const;
  Mat3 c4_rate_term(double phi, const Kinematics& k, const Mat3& Ldot) const;
  /// f(g, P, c) at the shear rate g = gamma_eq of L with the ZR production P and the coefficients
  /// c there; `at_rest` where g = 0. The public overloads that take L are this around the
  /// overloads below, which rate() calls with what it has computed once.
  template <class F>
  double at_shear_rate(const State& y, const Mat3& L, double at_rest, F f) const;
  /// pressure_break_factor from the caller's ZR production P and coefficients (at g > 0).
  double pressure_break_factor(const State& y, const Mat3& P, const Coefficients& c) const;
  /// extension_rate from the caller's alignment s, shear rate g, ZR production P and coefficients.
  double extension_rate(const State& y, double s, double g, const Mat3& P, const Coefficients& c) const;
  /// supported_density and load_opening_rate from the caller's shear rate, ZR production and coefficients.
  double supported_density(const State& y, const Mat3& P, const Coefficients& c) const;
  double load_opening_rate(const State& y, double g, const Mat3& P, const Coefficients& c) const;
  /// p_ref = -tr(P)/(3 r_ZR), the ZR law's steady structural pressure, and p_n = -h(zeta) tr(sp)/3.
  double reference_pressure(const Mat3& P, const Coefficients& c) const;
  double network_pressure(const State& y) const;
  /// The steady fabric of rate beta under L at phi.
  Mat3 steady_fabric_of_rate(const Mat3& L, double phi, double beta) const;
  int network_fabric_index() const { return p_.beta_network > 0 ? kNetworkFabric : kFabric; }
  double network_scale(double phi) const { return (p_.beta_network > 0 ? m_network_ : m_) * fabric_scale(phi); }
  std::unique_ptr<CoefficientLaw> law_;
  StructureParameters p_;
  double m_, m_network_ = 0;
  double fabric_scale_max_ = 1;  // f at which max(a_s, a_c) f = 2/sqrt 3
};

/// The structure parameters from subsection Material (keys fabric_rate, fabric_amplitude,
/// network_build, network_break, network_exponent, network_rest, network_viscous,
/// network_cooperative, network_alignment).
StructureParameters structure_parameters(const ParameterValues& material);

}  // namespace grainflow::constitutive

// The structured_zr law: it is the ZR law in steady simple shear, it freezes at rest, it is
// objective, its jump is the ZR jump, its analytic Jacobian and the stress-update tangent are
// right, and a reversal collapses the network and the pressure (which the ZR law cannot).
#include <gtest/gtest.h>

#include "constitutive/stress_update.h"
#include "structure_helpers.h"

namespace grainflow::testing {
namespace {

TEST(StructuredZR, SteadySimpleShearIsTheZhangRauenzahnStressAtAnyRate) {
  for (const char* m : {"0", "1", "2.5"}) {
  SCOPED_TRACE(std::string("network_viscous = ") + m);
  // m = 2.5 also with the load-bearing fabric and alignment-gated creation.
  const bool all = std::string(m) == "2.5";
  auto s = structured({{"network_viscous", m},
                       {"network_cooperative", std::string(m) == "1" ? "0.7" : "0"},
                       {"network_alignment", std::string(m) == "0" ? "0" : "3"},
                       {"network_fabric_rate", all ? "4" : "0"},
                       {"network_creation_alignment", all ? "2" : "0"},
                       {"network_viscous_floor", all ? "0.1" : "0"},
                       {"fabric_renewal", all ? "0.3" : "0"}});
  auto z = zr_dense();
  const auto& law = dynamic_cast<const StructuredZR&>(*s);
  for (double g : {-3.0, -0.1, 1e-4, 1e-2, 0.1, 1.0, 10.0, 300.0}) {
    const Mat3 L = simple_shear(g);
    const State ys = s->steady_state(L, 0.6);
    const State yz = z->steady_state(L, 0.6);
    const Mat3 ss = s->stress(ys, L), sz = z->stress(yz, L);
    // The steady fabric makes e = g + a:D'/m vanish exactly (m in closed form), so zeta = 1
    // and every extra factor is 1: equal to rounding of two 6x6 solves.
    EXPECT_LT((ss - sz).norm(), 1e-12 * sz.norm()) << "g=" << g;
    EXPECT_NEAR(ys[StructuredZR::kZeta], 1.0, 1e-12) << "g=" << g;
    EXPECT_LT(std::abs(law.misfit(ys, L)), 1e-12 * std::abs(g)) << "g=" << g;
    // ...and it is a fixed point of the rate, not just of steady_state().
    State f;
    s->rate(ys, L, Mat3::Zero(), f);
    EXPECT_LT(f.norm(), 1e-11 * std::max(1.0, std::abs(g)) * ys.norm()) << "g=" << g;
  }
  }
}

TEST(StructuredZR, SteadyStateOfAGeneralFlowIsAFixedPointOfTheRate) {
  // Shear with extra vorticity (u_x = 0.7 y, u_y = -0.3 x): the steady fabric lags more than
  // in simple shear, s < 1, e > 0, zeta < 1 (the quadratic root when creation is
  // cooperative). Shear plus planar extension (u_x = 0.7 y + 0.4 x, u_y = -0.4 y): less lag,
  // the raw alignment exceeds 1 and is clipped (docs/structure.md, "Domain"): e = 0 and
  // zeta = 1 there (before the clip e < 0 and zeta > 1; this test asserted zeta != 1).
  Mat3 rotational = simple_shear(0.7);
  rotational(1, 0) = -0.3;
  Mat3 extensional = simple_shear(0.7);
  extensional(0, 0) = 0.4;
  extensional(1, 1) = -0.4;
  for (const char* c : {"0", "0.5", "1"}) {
    // With c = 0.5 also fabric renewal (the steady fabric is then a fixed point in zeta).
    auto s = structured({{"network_cooperative", c}, {"fabric_renewal", std::string(c) == "0.5" ? "0.3" : "0"}});
    const auto& law = dynamic_cast<const StructuredZR&>(*s);
    for (const bool rot : {true, false}) {
      const Mat3& L = rot ? rotational : extensional;
      const State y = s->steady_state(L, 0.6);
      State f;
      s->rate(y, L, Mat3::Zero(), f);
      EXPECT_LT(f.norm(), 1e-12 * y.norm()) << c << (rot ? " rotational" : " extensional");
      if (rot) {
        EXPECT_LT(law.raw_alignment(y, L), 1.0) << c;
        EXPECT_GT(y[StructuredZR::kZeta], 0.0) << c;
        EXPECT_LT(y[StructuredZR::kZeta], 1.0) << c;
      } else {
        EXPECT_GT(law.raw_alignment(y, L), 1.0) << c;
        EXPECT_EQ(law.misfit(y, L), 0.0) << c;
        EXPECT_NEAR(y[StructuredZR::kZeta], 1.0, 1e-15) << c;
      }
    }
  }
}

TEST(StructuredZR, StartupFromTheUnjammedRestReachesTheZhangRauenzahnSteadyState) {
  // From zeta = 0.6 and an isotropic fabric, 40 strain units of shear: the slowest transient
  // is the network rebuild (rate k_b = 2 per strain): e^-80 is gone; CVODE at rtol 1e-11.
  auto s = structured({{"network_rest", "0.6"}});
  auto z = zr_dense();
  const double g = 0.1;
  ShearProtocol p{"startup", g, 1.0, 400.0};
  const auto run = run_point(*s, *make_shear_path(p), InitialState::rest, 0.6, method("cvode", 1e-2, 1e-11), 100.0);
  const Mat3 ref = z->stress(z->steady_state(simple_shear(g), 0.6), simple_shear(g));
  EXPECT_LT((run.samples.back().sigma - ref).norm(), 1e-8 * ref.norm());
  EXPECT_NEAR(run.samples.back().y[StructuredZR::kZeta], 1.0, 1e-8);
  EXPECT_NEAR(run.samples.front().y[StructuredZR::kZeta], 0.6, 0.0);
}

TEST(StructuredZR, CessationFreezesNetworkAndFabricAndKeepsTheRestStress) {
  auto s = structured();
  const double g = 0.1, t_stop = 100.0, end = 200.0;
  ShearProtocol p{"cessation", g, t_stop, end};
  const auto run = run_point(*s, *make_shear_path(p), InitialState::steady, 0.6, method("implicit", 0.05), 10.0);
  // Samples at t_stop- and t_stop+ (the jump), then rest.
  std::size_t i0 = 0;
  while (!(run.samples[i0].t == t_stop && run.samples[i0 + 1].t == t_stop)) ++i0;
  const State& before = run.samples[i0].y;
  const State& after = run.samples[i0 + 1].y;
  // Internal variables are continuous through the jump and exactly frozen at rest (their
  // rates are proportional to gamma_eq = 0; Newton converges to the same numbers).
  for (std::size_t i = i0 + 1; i < run.samples.size(); ++i) {
    EXPECT_EQ(run.samples[i].y[StructuredZR::kZeta], before[StructuredZR::kZeta]);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(run.samples[i].y[StructuredZR::kFabric + k], before[StructuredZR::kFabric + k]);
  }
  // The stress drops by c4 D = A4/g * g/2 = 0.025 in sigma_xy at once, then relaxes at
  // 1/tau = gamma_min/kappa = 2e-6: after 100 time units sigma_xy = sp_xy e^{-2e-4}.
  const double sxy_after = run.samples[i0 + 1].sigma(0, 1);
  EXPECT_NEAR(run.samples[i0].sigma(0, 1) - sxy_after, 0.025, 1e-12);
  EXPECT_NEAR(after[3], before[3], 1e-15);
  const double expected = sxy_after * std::exp(-(end - t_stop) * 1e-6 / 0.5);
  // SDIRK2 at h = 0.05 on a decay rate 2e-6: error (h r)^3 ~ 1e-21 per step.
  EXPECT_NEAR(run.samples.back().sigma(0, 1), expected, 1e-12 * std::abs(expected));
  EXPECT_GT(run.samples.back().sigma(0, 1), 0.99 * run.samples[i0].sigma(0, 1) - 0.025);
}

TEST(StructuredZR, JumpChangesTheStressByC4DeltaDAndKeepsTheStructure) {
  // Constant-law c4 = 0.3: reversal from +g to -g changes sigma by c4 (D+ - D-) = -c4 g in xy.
  auto s = structured_constant_c4();
  const double g = 1.5;
  State y = s->steady_state(simple_shear(g), 0.6);
  const State y0 = y;
  const Mat3 before = s->stress(y, simple_shear(g));
  s->jump(y, simple_shear(g), simple_shear(-g));
  const Mat3 after = s->stress(y, simple_shear(-g));
  EXPECT_NEAR(after(0, 1) - before(0, 1), -0.3 * g, 1e-14);
  EXPECT_EQ(y.tail(7), y0.tail(7));  // phi, zeta, a
}

TEST(StructuredZR, AlignedViscousPartVanishesAtAReversalAndReturnsWithTheFabric) {
  // network_alignment q = 2: v = ((1 + s)/2)^2 with s = 1 before and s = -1 just after a
  // reversal from the steady state, so sigma drops from sp + c4 D to sp exactly; a 90 degree
  // turned fabric (s = 0) carries a quarter of it.
  auto s = structured_constant_c4({{"network_alignment", "2"}});
  const auto& law = dynamic_cast<const StructuredZR&>(*s);
  const double g = 1.5;
  State y = s->steady_state(simple_shear(g), 0.6);
  EXPECT_NEAR(law.viscous_factor(y, simple_shear(g)), 1.0, 1e-12);
  const Mat3 before = s->stress(y, simple_shear(g));
  s->jump(y, simple_shear(g), simple_shear(-g));
  const Mat3 after = s->stress(y, simple_shear(-g));
  EXPECT_NEAR(before(0, 1) - after(0, 1), 0.3 * g / 2, 1e-13);
  EXPECT_NEAR(after(0, 1), y[3], 1e-14);
  EXPECT_NEAR(law.viscous_factor(y, simple_shear(-g)), 0.0, 1e-12);
  // Turn the fabric by 45 degrees in the shear plane (a_xy -> 0, a_xx - a_yy from 2 a_xy): s = 0.
  State r = s->steady_state(simple_shear(g), 0.6);
  const double axy = r[StructuredZR::kFabric + 3];
  r[StructuredZR::kFabric + 3] = 0;
  r[StructuredZR::kFabric + 0] += axy, r[StructuredZR::kFabric + 1] -= axy;
  // a:D' only sees a_xy in simple shear, now 0: s = 0 and v = (1/2)^2.
  EXPECT_NEAR(law.viscous_factor(r, simple_shear(g)), 0.25, 1e-12);
}

TEST(StructuredZR, NetworkBorneViscousPartJumpsByZetaToTheMC4DeltaD) {
  // network_viscous m = 1: sigma = sp + zeta c4 D; a jump at zeta = 0.4 changes sigma_xy by
  // 0.4 c4 (D+ - D-) = -0.4 c4 g, and by the full ZR c4 jump at the steady zeta = 1.
  auto s = structured_constant_c4({{"network_viscous", "1"}});
  const double g = 1.5;
  for (const double zeta : {1.0, 0.4}) {
    State y = s->steady_state(simple_shear(g), 0.6);
    y[StructuredZR::kZeta] = zeta;
    const Mat3 before = s->stress(y, simple_shear(g));
    s->jump(y, simple_shear(g), simple_shear(-g));
    const Mat3 after = s->stress(y, simple_shear(-g));
    EXPECT_NEAR(after(0, 1) - before(0, 1), -zeta * 0.3 * g, 1e-14) << zeta;
    EXPECT_EQ(y[StructuredZR::kZeta], zeta);
  }
}

// Simple shear seen by an observer turning at rate w about z (as methods_test.cc).
class RotatedShear final : public LoadingPath {
 public:
  RotatedShear(ShearProtocol p, double w) : p_(p), w_(w), plain_(make_shear_path(p)) {}
  static Mat3 Q(double a) {
    Mat3 q = Mat3::Identity();
    q(0, 0) = q(1, 1) = std::cos(a);
    q(0, 1) = -std::sin(a);
    q(1, 0) = std::sin(a);
    return q;
  }
  Mat3 rotate(const Mat3& L0, double t) const {
    Mat3 Om = Mat3::Zero();
    Om(0, 1) = -w_;
    Om(1, 0) = w_;
    return Q(w_ * t) * L0 * Q(w_ * t).transpose() + Om;
  }
  Mat3 L(double t) const override { return rotate(plain_->L(t), t); }
  Mat3 L_before(double t) const override { return rotate(plain_->L_before(t), t); }
  Mat3 Ldot(double t) const override {
    const double h = 1e-6;
    return (rotate(plain_->L(t), t + h) - rotate(plain_->L(t), t - h)) / (2 * h);
  }
  std::vector<double> jumps() const override { return plain_->jumps(); }
  bool constant_on(double, double) const override { return false; }
  double end_time() const override { return p_.end_time; }

 private:
  ShearProtocol p_;
  double w_;
  std::unique_ptr<LoadingPath> plain_;
};

TEST(StructuredZR, SuperposedRotationRotatesStressAndFabricOnly) {
  auto s = structured({{"network_rest", "0.7"}, {"network_viscous", "1"}, {"network_alignment", "2"},
                       {"network_fabric_rate", "4"}, {"network_creation_alignment", "1"}, {"fabric_renewal", "0.3"}});
  const double w = 2.3;
  ShearProtocol p{"reversal", 1.5, 1.0, 3.0};
  const auto plain = run_point(*s, *make_shear_path(p), InitialState::rest, 0.6, method("cvode", 1e-2, 1e-12), 0.1);
  const RotatedShear rotated(p, w);
  const auto rot = run_point(*s, rotated, InitialState::rest, 0.6, method("cvode", 1e-2, 1e-12), 0.1);
  ASSERT_EQ(plain.samples.size(), rot.samples.size());
  double es = 0, ea = 0, ez = 0, ss = 0, sa = 0;
  for (std::size_t i = 0; i < plain.samples.size(); ++i) {
    const Mat3 q = RotatedShear::Q(w * plain.samples[i].t);
    es = std::max(es, (rot.samples[i].sigma - q * plain.samples[i].sigma * q.transpose()).norm());
    ea = std::max(ea, (fabric(rot.samples[i].y) - q * fabric(plain.samples[i].y) * q.transpose()).norm());
    const auto an = [](const State& y) { return from_voigt(y.segment<6>(StructuredZR::kNetworkFabric)); };
    ea = std::max(ea, (an(rot.samples[i].y) - q * an(plain.samples[i].y) * q.transpose()).norm());
    ez = std::max(ez, std::abs(rot.samples[i].y[StructuredZR::kZeta] - plain.samples[i].y[StructuredZR::kZeta]));
    // The evolution is traceless (dev D, spin terms): the fabric stays a deviator.
    EXPECT_LT(std::abs(fabric(rot.samples[i].y).trace()), 1e-14);
    ss = std::max(ss, plain.samples[i].sigma.norm());
    sa = std::max(sa, fabric(plain.samples[i].y).norm());
  }
  // CVODE at rtol 1e-12 on both runs (the rotated one is not autonomous): ~1e-9 relative.
  EXPECT_LT(es / ss, 1e-8);
  EXPECT_LT(ea / sa, 1e-8);
  EXPECT_LT(ez, 1e-8);
}

TEST(StructuredZR, AnalyticJacobianMatchesFiniteDifferences) {
  // The one-fabric law, and the full law (load-bearing fabric, gated creation and viscous
  // part, misfit exponent) under a changing L (the -v (dc4/dt) D term depends on the state).
  Mat3 Ldot = Mat3::Zero();
  Ldot(0, 1) = 0.7;
  Ldot(1, 1) = 0.2;
  Ldot(2, 2) = -0.2;
  // The full law also with destruction by the contact fabric (w = 0.6: both alignments) and
  // aligned production (q_p = 1.7).
  for (const char* w : {"", "0", "0.6"}) {
    const bool full = *w != 0;
    SCOPED_TRACE(full ? std::string("full law, network_break_contact = ") + w : "one-fabric law");
    auto s = full ? structured({{"network_exponent", "1.5"}, {"network_cooperative", "0.6"},
                                {"network_fabric_rate", "0.8"}, {"network_creation_alignment", "1.6"},
                                {"network_viscous", "5"}, {"network_alignment", "0.3"},
                                {"network_break_exponent", "2.3"}, {"network_viscous_floor", "0.05"},
                                {"fabric_renewal", "0.3"}, {"network_break_phi_slope", "40"},
                                {"network_break_phi_reference", "0.58"}, {"network_break_contact", w},
                                {"network_load_alignment", std::string(w) == "0.6" ? "1.7" : "0"},
                                {"network_unloading", std::string(w) == "0.6" ? "3.5" : "2.5"},
                                {"network_rigidity", std::string(w) == "0.6" ? "0.2" : "0.55"},
                                {"network_collapse", std::string(w) == "0.6" ? "0" : "12"}})
                  : structured({{"network_exponent", "1.5"}, {"network_cooperative", "0.6"}});
    Mat3 L = simple_shear(0.8);
    L(1, 0) = -0.3;
    L(0, 0) = 0.2;
    L(2, 2) = -0.1;
    State y = s->steady_state(simple_shear(1.0), 0.6);
    y[StructuredZR::kZeta] = 0.4;
    y.segment<6>(StructuredZR::kFabric) *= -0.5;
    if (full) y.segment<6>(StructuredZR::kNetworkFabric) *= -0.3;
    for (const Mat3& ld : {Mat3(Mat3::Zero()), Ldot}) {
      Eigen::MatrixXd J, Jfd;
      s->rate_jacobian(y, L, ld, J);
      s->Model::rate_jacobian(y, L, ld, Jfd);
      // Central differences with h = 1e-7 max(1,|y|): truncation ~1e-14, rounding ~1e-9.
      EXPECT_LT((J - Jfd).norm(), 1e-7 * J.norm());
    }
  }
}

// The stage Jacobians of the tangent are taken at the converged stage values (this law's J
// depends on zeta and a, unlike the ZR law's).
TEST(StructuredZR, StressUpdateTangentMatchesFiniteDifferences) {
  for (const bool full : {false, true}) {
    auto model = full ? structured({{"network_fabric_rate", "0.8"}, {"network_creation_alignment", "1.6"},
                                    {"network_viscous", "5"}, {"network_alignment", "0.3"},
                                    {"network_break_exponent", "2.3"}, {"network_viscous_floor", "0.05"},
                                    {"fabric_renewal", "0.3"}})
                      : structured();
    Mat3 L0 = simple_shear(1.2), L1 = simple_shear(-1.0);
    L1(1, 0) = 0.3;
    L1(0, 0) = 0.1;
    L1(1, 1) = -0.1;
    const State y0 = model->steady_state(L0, 0.6);
    const double dt = 0.02;
    // As for the ZR law (methods_test.cc): differences of h = 1e-5 on both sides, 1e-7 relative.
    EXPECT_LT(tangent_fd_error(*model, y0, L0, L1, dt), 1e-7) << (full ? "full law" : "one-fabric law");
  }
}

struct ReversalNumbers {
  double p_ss, p_min, strain_p_min, zeta_min, strain_fabric_flip, strain_p90, strain_sxy_zero;
  double p_end, zeta_end;  // at the end of the run
};

// Steady simple shear (s = 1, e = 0, zeta = 1) of the structured law m is the ZR one at every rate.
void expect_steady_simple_shear_is_zr(const Model& m) {
  auto z = zr_dense();
  for (double rate : {0.01, 0.1, 3.0}) {
    const Mat3 L = simple_shear(rate);
    const Mat3 sz = z->stress(z->steady_state(L, 0.6), L);
    EXPECT_LT((m.stress(m.steady_state(L, 0.6), L) - sz).norm(), 1e-12 * sz.norm()) << "gamma_dot = " << rate;
  }
}

ReversalNumbers reversal_numbers(const Model& m, double g, double t_switch, double end, double phi = 0.6) {
  ShearProtocol p{"reversal", g, t_switch, end};
  const auto run = run_point(m, *make_shear_path(p), InitialState::steady, phi, method("cvode", 1e-2, 1e-10), 0.01);
  ReversalNumbers r{};
  std::size_t i0 = 0;
  while (run.samples[i0].t < t_switch) ++i0;
  r.p_ss = pressure(run.samples[i0].sigma);
  r.p_min = r.p_ss;
  r.zeta_min = 1;
  r.strain_fabric_flip = r.strain_p90 = r.strain_sxy_zero = NAN;
  for (std::size_t i = i0 + 1; i < run.samples.size(); ++i) {
    const auto& s = run.samples[i];
    const double strain = g * (s.t - t_switch);
    const double pr = pressure(s.sigma);
    if (pr < r.p_min) r.p_min = pr, r.strain_p_min = strain;
    // The ZR law has neither network nor fabric (its state ends at phi): zeta stays 1 and the
    // fabric flip is undefined (NaN); reading those entries of its state would read past it.
    const bool structured_state = s.y.size() >= StructuredZR::kFabric + 6 && s.y.size() > StructuredZR::kZeta;
    if (structured_state) r.zeta_min = std::min(r.zeta_min, s.y[StructuredZR::kZeta]);
    if (structured_state && std::isnan(r.strain_fabric_flip) && fabric_angle_deg(s.y) > 0) r.strain_fabric_flip = strain;
    if (std::isnan(r.strain_sxy_zero) && s.sigma(0, 1) < 0) r.strain_sxy_zero = strain;
    if (std::isnan(r.strain_p90) && strain > r.strain_p_min && pr > r.p_min + 0.9 * (r.p_ss - r.p_min))
      r.strain_p90 = strain;
    r.p_end = pr;
    r.zeta_end = structured_state ? s.y[StructuredZR::kZeta] : 1.0;
  }
  return r;
}

// k_d(phi) = k_d exp(-kappa (phi - phi_ref)): at phi_ref and with kappa = 0 the law is the
// one without it (exactly: the same arithmetic), and with kappa > 0 the denser state loses
// less of its network after a reversal; the steady state does not depend on k_d (e = 0).
TEST(StructuredZR, DestructionAcrossStatesSparesTheDenserNetwork) {
  auto plain = structured({{"network_break", "30"}, {"network_break_exponent", "2"}});
  auto sloped = structured({{"network_break", "30"}, {"network_break_exponent", "2"}, {"network_break_phi_slope", "100"},
                            {"network_break_phi_reference", "0.6"}});
  const auto a = reversal_numbers(*plain, 1.0, 2.0, 2.6), b = reversal_numbers(*sloped, 1.0, 2.0, 2.6);
  EXPECT_EQ(a.zeta_min, b.zeta_min);
  EXPECT_EQ(a.p_min, b.p_min);
  // exp(-100 x 0.04) = 0.018 between phi = 0.58 and 0.62: the denser network must break visibly less.
  const auto* law = dynamic_cast<const StructuredZR*>(sloped.get());
  ASSERT_NE(law, nullptr);
  EXPECT_NEAR(law->break_rate(0.62) / law->break_rate(0.58), std::exp(-4.0), 1e-12);
  const auto loose = reversal_numbers(*sloped, 1.0, 2.0, 2.6, 0.58), dense = reversal_numbers(*sloped, 1.0, 2.0, 2.6, 0.62);
  EXPECT_GT(dense.zeta_min, loose.zeta_min + 0.1) << loose.zeta_min << " " << dense.zeta_min;
  for (double phi : {0.58, 0.62}) {
    const State y = sloped->steady_state(simple_shear(1.0), phi), y0 = plain->steady_state(simple_shear(1.0), phi);
    EXPECT_EQ(y[StructuredZR::kZeta], 1.0);
    EXPECT_LT((sloped->stress(y, simple_shear(1.0)) - plain->stress(y0, simple_shear(1.0))).norm(), 1e-12);
  }
}


// fabric_amplitude_phi_slope lambda: every fabric target scales with f(phi) = exp(-lambda (phi
// - phi_ref)). The fabric equations are linear in the fabric with those targets as sources and
// the alignment is measured against the steady fabric at the same phi, so the fabrics scale by
// f and nothing else changes: the network and the stress of a reversal are those of the law
// without it (to the integrator's tolerance: with lambda != 0 its Jacobian is by differences).
// Where f would take a target out of the fabric domain it is held at the bound.
TEST(StructuredZR, FabricAmplitudeAcrossStatesScalesTheFabricAndNothingElse) {
  const std::map<std::string, std::string> keys = {{"network_break", "30"}, {"fabric_renewal", "0.3"},
                                                   {"network_fabric_rate", "3"}, {"network_creation_alignment", "1"}};
  auto with = [&](const char* slope) {
    auto k = keys;
    k["fabric_amplitude_phi_slope"] = slope;
    return structured(k);
  };
  auto plain = structured(keys), sloped = with("23");
  const auto* law = dynamic_cast<const StructuredZR*>(sloped.get());
  ASSERT_NE(law, nullptr);
  EXPECT_EQ(law->fabric_scale(0.6), 1.0);
  for (double phi : {0.58, 0.6, 0.62}) {
    const double f = std::exp(-23 * (phi - 0.6));
    EXPECT_NEAR(law->fabric_scale(phi), f, 1e-15 * f);
    const Mat3 L = simple_shear(1.0);
    const State y = sloped->steady_state(L, phi), y0 = plain->steady_state(L, phi);
    const double ratio = y.segment<6>(StructuredZR::kFabric).norm() / y0.segment<6>(StructuredZR::kFabric).norm();
    EXPECT_NEAR(ratio, f, 1e-12) << "phi " << phi;
    EXPECT_NEAR(y.segment<6>(StructuredZR::kNetworkFabric).norm() / y0.segment<6>(StructuredZR::kNetworkFabric).norm(), f,
                1e-12);
    EXPECT_EQ(law->alignment(y, L), 1.0);
    EXPECT_LT((sloped->stress(y, L) - plain->stress(y0, L)).norm(), 1e-12 * plain->stress(y0, L).norm());
    // The reversal: the same collapse and rebuild (the fabric scaled by f).
    const auto r0 = reversal_numbers(*plain, 1.0, 2.0, 2.6, phi), r = reversal_numbers(*sloped, 1.0, 2.0, 2.6, phi);
    EXPECT_NEAR(r.zeta_min, r0.zeta_min, 1e-6) << "phi " << phi;
    EXPECT_NEAR(r.p_min / r.p_ss, r0.p_min / r0.p_ss, 1e-6) << "phi " << phi;
    EXPECT_NEAR(r.strain_fabric_flip, r0.strain_fabric_flip, 1e-9) << "phi " << phi;
    // The measured fabric after the reversal, renewed by new contacts (fabric_renewal): f times.
    ShearProtocol p{"reversal", 1.0, 2.0, 2.3};
    const auto m = method("cvode", 1e-2, 1e-10);
    const State e0 = run_point(*plain, *make_shear_path(p), InitialState::steady, phi, m, 0.01).samples.back().y;
    const State e = run_point(*sloped, *make_shear_path(p), InitialState::steady, phi, m, 0.01).samples.back().y;
    EXPECT_LT(e0[StructuredZR::kZeta], 0.9);  // contacts are being renewed
    EXPECT_LT((e.segment<6>(StructuredZR::kFabric) - f * e0.segment<6>(StructuredZR::kFabric)).norm(),
              1e-6 * f * e0.segment<6>(StructuredZR::kFabric).norm())
        << "phi " << phi;
  }
  // A loose state where exp(-lambda (phi - phi_ref)) would leave the domain: held at the bound.
  auto steep = with("100");
  const auto* s = dynamic_cast<const StructuredZR*>(steep.get());
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->fabric_scale(0.3) * 0.3, 2 / std::sqrt(3.0), 1e-9);  // a_c = 0.3 > a_s = 0.1 sets the bound
  const State y = steep->steady_state(simple_shear(1.0), 0.3);
  EXPECT_NO_THROW(s->check_admissible(y, "at the loose steady state"));
  EXPECT_LE(y.segment<6>(StructuredZR::kFabric).norm(), StructuredZR::kFabricBound);
}

// network_break_contact w: the contacts open by the alignment of the measured contact
// fabric (turned within a strain ~ ln 2/beta after a reversal), creation still waits for the
// slow load-bearing fabric (docs/structure.md). It must shorten the destruction and leave
// the rebuild delayed; it must not act where the two fabrics agree.
TEST(StructuredZR, DestructionByTheContactFabricEndsWhenItTurnsWhileCreationWaits) {
  const double g = 0.1, t_s = 100.0;
  // Slow load-bearing fabric (beta_n = 0.8 against beta = 20), creation gated by it (q_c = 2).
  std::map<std::string, std::string> keys = {{"network_fabric_rate", "0.8"}, {"network_creation_alignment", "2"}};
  struct Run {
    double zeta_min = 1, zeta_at_03 = NAN, misfit_at_03 = NAN;
  };
  auto reversal = [&](const Model& m) {
    const auto& law = dynamic_cast<const StructuredZR&>(m);
    ShearProtocol p{"reversal", g, t_s, t_s + 4.0};
    const auto run = run_point(m, *make_shear_path(p), InitialState::steady, 0.6, method("cvode", 1e-2, 1e-10), 0.01);
    Run r;
    for (const auto& smp : run.samples) {
      if (smp.t <= t_s) continue;
      const double strain = g * (smp.t - t_s);
      r.zeta_min = std::min(r.zeta_min, smp.y[StructuredZR::kZeta]);
      if (std::isnan(r.zeta_at_03) && strain >= 0.3)
        r.zeta_at_03 = smp.y[StructuredZR::kZeta], r.misfit_at_03 = law.misfit(smp.y, simple_shear(-g));
    }
    return r;
  };
  auto with_w = [&](const char* w, std::map<std::string, std::string> extra = {}) {
    auto kv = keys;
    kv["network_break_contact"] = w;
    for (const auto& [k, v] : extra) kv[k] = v;
    return structured(kv);
  };
  const Run a = reversal(*with_w("0")), b = reversal(*with_w("1"));
  std::printf("w = 0: zeta_min %.3g, at strain 0.3 zeta %.3g misfit/2g %.3g; w = 1: %.3g, %.3g, %.3g\n", a.zeta_min,
              a.zeta_at_03, a.misfit_at_03 / (2 * g), b.zeta_min, b.zeta_at_03, b.misfit_at_03 / (2 * g));
  // At reversed strain 0.3 the contact fabric has turned (ln 2/20 = 0.035 plus the lag), the
  // load-bearing one not (exp(-0.8 x 0.3) = 0.79 of the old fabric left: s_n ~ -0.6).
  EXPECT_LT(b.misfit_at_03, 0.05 * 2 * g);
  EXPECT_GT(a.misfit_at_03, 0.5 * 2 * g);
  // Destruction that ends with the contact fabric's turn leaves more of the network...
  EXPECT_GT(b.zeta_min, a.zeta_min + 0.1);
  // ...which is not rebuilt while the load-bearing fabric still points the old way (creation
  // gated by ((1 + s_n)/2)^2 ~ 0.04): zeta at strain 0.3 within 0.1 of its minimum.
  EXPECT_LT(b.zeta_at_03, b.zeta_min + 0.1);
  // Must not act: (1) without a load-bearing fabric both alignments are the measured one, w is
  // ignored exactly; (2) with beta_n = beta the two fabrics evolve alike from the same steady
  // start, s_a = s_n, and w changes nothing beyond rounding; (3) steady simple shear at any w.
  const Run c0 = reversal(*structured({{"network_break_contact", "0"}}));
  const Run c1 = reversal(*structured({{"network_break_contact", "1"}}));
  EXPECT_EQ(c0.zeta_min, c1.zeta_min);
  EXPECT_EQ(c0.zeta_at_03, c1.zeta_at_03);
  const Run e0 = reversal(*with_w("0", {{"network_fabric_rate", "20"}})), e1 = reversal(*with_w("1", {{"network_fabric_rate", "20"}}));
  EXPECT_NEAR(e0.zeta_min, e1.zeta_min, 1e-8);
  EXPECT_NEAR(e0.zeta_at_03, e1.zeta_at_03, 1e-8);
  auto s1 = with_w("1");
  auto z = zr_dense();
  for (double rate : {0.01, 0.1, 3.0}) {
    const Mat3 L = simple_shear(rate);
    const State ys = s1->steady_state(L, 0.6);
    EXPECT_LT((s1->stress(ys, L) - z->stress(z->steady_state(L, 0.6), L)).norm(), 1e-12 * z->stress(z->steady_state(L, 0.6), L).norm());
    State f;
    s1->rate(ys, L, Mat3::Zero(), f);
    EXPECT_LT(f.norm(), 1e-11 * std::max(1.0, rate) * ys.norm());
  }
}

// network_load_alignment q_p: the structural stress is produced as zeta^n ((1 + s)/2)^q_p
// (the fabric factor of stress = coordination x force x fabric). With no destruction (k_d =
// 0) the network stays whole through a reversal, as the DEM's nearly does at phi = 0.62, yet
// the pressure must dip while the load-bearing fabric points the old way; with q_p = 0 the
// law is then the ZR law, whose pressure does not move.
TEST(StructuredZR, AlignedProductionLowersThePressureOfAWholeNetworkAfterAReversal) {
  const double g = 0.1;
  std::map<std::string, std::string> keys = {{"network_break", "0"}, {"network_fabric_rate", "0.8"}};
  auto plain = structured(keys);
  keys["network_load_alignment"] = "2";
  auto aligned = structured(keys);
  const auto a = reversal_numbers(*plain, g, 100.0, 140.0), b = reversal_numbers(*aligned, g, 100.0, 140.0);
  std::printf("q_p = 0: p_min/p_ss %.4g, zeta_min %.4g; q_p = 2: p_min/p_ss %.3g at strain %.3g, zeta_min %.4g, p90 %.3g\n",
              a.p_min / a.p_ss, a.zeta_min, b.p_min / b.p_ss, b.strain_p_min, b.zeta_min, b.strain_p90);
  EXPECT_NEAR(a.p_min, a.p_ss, 1e-9 * a.p_ss);
  EXPECT_EQ(b.zeta_min, 1.0);
  // Production ((1 + s_n)/2)^2 ~ 0 until a_n (rate 0.8 per unit strain) has turned, while sp
  // relaxes at the ZR rate (tau_p = kappa/g: strain 0.5): the pressure falls well below steady
  // and comes back once a_n has turned (strain of order 1/beta_n).
  EXPECT_LT(b.p_min, 0.7 * b.p_ss);
  EXPECT_GT(b.strain_p_min, 0.2);
  EXPECT_LT(b.strain_p90, 4.0);
  // Steady simple shear (s = 1) is the ZR one at every rate.
  expect_steady_simple_shear_is_zr(*aligned);
}

// network_unloading u: the structural stress is lost at u k_d e while contacts go at k_d e.
// The network's own history does not depend on u (zeta, the fabrics), only how much load it
// sheds as it loses contacts: with u = 4 the pressure minimum after a reversal is about the
// u-th power of the u = 1 one's share lost to destruction, i.e. deeper, at the same zeta_min;
// u = 1 is the law without the key, and steady simple shear (e = 0) is unchanged.
// The reversal (gamma_dot 0.1, switch at 100) of a law with k_d = 8, k_b = 4 (zeta_min 0.60)
// without and with key = value; the network's history must not depend on the key, and steady
// simple shear stays the ZR one.
std::pair<ReversalNumbers, ReversalNumbers> reversal_without_and_with(const std::string& key, const std::string& value) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}};
  const auto a = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  keys[key] = value;
  auto with = structured(keys);
  const auto b = reversal_numbers(*with, 0.1, 100.0, 140.0);
  std::printf("%s = %s: p_min/p_ss %.4g -> %.4g, zeta_min %.4g -> %.4g, p90 %.3g -> %.3g\n", key.c_str(), value.c_str(),
              a.p_min / a.p_ss, b.p_min / b.p_ss, a.zeta_min, b.zeta_min, a.strain_p90, b.strain_p90);
  EXPECT_NEAR(b.zeta_min, a.zeta_min, 1e-6);
  expect_steady_simple_shear_is_zr(*with);
  return {a, b};
}

TEST(StructuredZR, UnloadingShedsTheStressFasterThanTheContactsWithTheSameNetwork) {
  const auto [a, b] = reversal_without_and_with("network_unloading", "4");
  EXPECT_LT(b.p_min / b.p_ss, 0.5 * (a.p_min / a.p_ss));
  const auto [a1, b1] = reversal_without_and_with("network_unloading", "1");
  EXPECT_EQ(b1.p_min, a1.p_min);  // the default is u = 1, bit for bit
}

// network_rigidity zeta_c: sigma = max(0, zeta - zeta_c)/(1 - zeta_c) sp + v c4 D. While the
// network is below the threshold after a reversal it carries nothing: the pressure (v c4 D is
// traceless) is exactly 0 there, where without the threshold it only dips; zeta's history does
// not depend on zeta_c, and steady simple shear (zeta = 1, h = 1) is the ZR one at every rate.
TEST(StructuredZR, ANetworkBelowRigidityCarriesNoStress) {
  const auto [a, b] = reversal_without_and_with("network_rigidity", "0.7");
  ASSERT_LT(b.zeta_min, 0.7);
  EXPECT_GT(a.p_min, 0.3 * a.p_ss);
  EXPECT_EQ(b.p_min, 0.0);
  EXPECT_TRUE(std::isfinite(b.strain_p90));  // the pressure returns once the network is rigid again
}

// network_collapse k_f: below the rigidity threshold zeta_c the network loses contacts at
// k_f g zeta (1 - zeta/zeta_c) on top of the misfit's destruction. Checked against that
// formula through rate() at a state below zeta_c (an independent path), and in runs: a
// reversal that takes the network below zeta_c collapses it further, a run that stays above
// it is the same bytes as the law without the key, steady simple shear is the ZR one, and
// the steady state of a flow whose fixed point lies below zeta_c is a fixed point of the rate.
TEST(StructuredZR, AFloppyNetworkCollapsesBelowRigidityAndNowhereElse) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}, {"network_rigidity", "0.7"}};
  auto without = structured(keys);
  // k_f = 10 < the k_b (1 - z)/(z (1 - z/zeta_c)) of every z below zeta_c: creation outruns
  // the collapse and the network is rebuilt (with k_f = 30 it stays floppy at zeta ~ 0.14).
  keys["network_collapse"] = "10";
  auto with = structured(keys);
  expect_steady_simple_shear_is_zr(*with);
  // The rate: the same state below zeta_c, the difference is the collapse alone.
  const Mat3 L = simple_shear(0.4);
  State y = with->steady_state(simple_shear(1.0), 0.6);
  y[StructuredZR::kZeta] = 0.5;
  y.segment<6>(StructuredZR::kFabric) *= -0.5;
  State fa, fb;
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_NEAR(fb[StructuredZR::kZeta] - fa[StructuredZR::kZeta], -10 * 0.4 * 0.5 * (1 - 0.5 / 0.7), 1e-13);
  fb[StructuredZR::kZeta] = fa[StructuredZR::kZeta];
  EXPECT_EQ((fb - fa).norm(), 0.0);  // nothing but zeta's rate moves
  y[StructuredZR::kZeta] = 0.7;      // at the threshold and above: no collapse
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_EQ((fb - fa).norm(), 0.0);
  // A reversal below the threshold: deeper.
  const auto a = reversal_numbers(*without, 0.1, 100.0, 140.0), b = reversal_numbers(*with, 0.1, 100.0, 140.0);
  std::printf("network_collapse = 10: zeta_min %.4g -> %.4g\n", a.zeta_min, b.zeta_min);
  ASSERT_LT(a.zeta_min, 0.7);
  EXPECT_LT(b.zeta_min, a.zeta_min - 0.03);  // 0.605 -> 0.556
  EXPECT_TRUE(std::isfinite(b.strain_p90));  // and it is rebuilt
  // A reversal that stays above the threshold (zeta_c = 0.1, weak destruction): the same bytes.
  keys = {{"network_break", "1"}, {"network_build", "4"}, {"network_rigidity", "0.1"}};
  const auto c = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  keys["network_collapse"] = "30";
  const auto d = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  ASSERT_GT(c.zeta_min, 0.1);
  EXPECT_EQ(c.zeta_min, d.zeta_min);
  EXPECT_EQ(c.p_min, d.p_min);
  // The steady state of shear with extra vorticity (s < 1, e > 0) whose fixed point without
  // the collapse lies below zeta_c = 0.99: the largest root with it, a fixed point of the rate.
  Mat3 rotational = simple_shear(0.7);
  rotational(1, 0) = -0.3;
  keys = {{"network_break", "200"}, {"network_rigidity", "0.99"}};
  auto plain = structured(keys);
  keys["network_collapse"] = "50";
  auto collapsing = structured(keys);
  const State y0 = plain->steady_state(rotational, 0.6), y1 = collapsing->steady_state(rotational, 0.6);
  ASSERT_LT(y0[StructuredZR::kZeta], 0.99);
  EXPECT_LT(y1[StructuredZR::kZeta], y0[StructuredZR::kZeta]);
  State f;
  collapsing->rate(y1, rotational, Mat3::Zero(), f);
  EXPECT_LT(f.norm(), 1e-12 * y1.norm());
  EXPECT_THROW(structured({{"network_collapse", "1"}}), InputError);  // needs network_rigidity
}

// The lowest zeta after the shear direction turns by `angle` degrees in the flow-vorticity
// plane (180: the reversal) at gamma_dot = 0.1, from steady shear, over a strain of 4.
double zeta_min_after_turn(const Model& m, double angle) {
  ShearProtocol p{"rotation", 0.1, 100.0, 140.0};
  p.rotation_angle = angle;
  const auto run = run_point(m, *make_shear_path(p), InitialState::steady, 0.6, method("cvode", 1e-2, 1e-10), 0.01);
  double z = 1;
  for (const auto& s : run.samples) z = std::min(z, s.y[StructuredZR::kZeta]);
  return z;
}

// network_break_pressure_exponent nu: contacts and their stress are destroyed at k_d
// (p_ref/p_n)^nu, p_n the pressure the network carries, p_ref the ZR law's steady structural
// pressure at the same phi and rate. Checked through rate() against that formula (p_n = p_ref/4
// gives 4 x the destruction of the law without the key, a network carrying nothing the floor's
// 100 x), in steady simple shear (the ZR stress: e = 0), at the steady state of a flow with
// e > 0 (a fixed point of the rate), and in runs: a turn unloads the network, its contacts
// open faster, and the loss after a reversal grows against that after a 90-degree turn.
TEST(StructuredZR, ContactsOpenFasterAsTheNetworkUnloads) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}};
  auto without = structured(keys);
  keys["network_break_pressure_exponent"] = "1";
  auto with = structured(keys);
  const auto& law = dynamic_cast<const StructuredZR&>(*with);
  expect_steady_simple_shear_is_zr(*with);
  const Mat3 L = simple_shear(0.4);
  State y = with->steady_state(L, 0.6);
  EXPECT_NEAR(law.pressure_break_factor(y, L), 1.0, 1e-12);  // the steady pressure is p_ref
  // A network at a quarter of its steady pressure, its fabric turned half away (e > 0).
  y.head<6>() *= 0.25;
  y.segment<6>(StructuredZR::kFabric) *= -0.5;
  const double e = law.misfit(y, L);
  ASSERT_GT(e, 0.1 * 0.4);
  EXPECT_NEAR(law.pressure_break_factor(y, L), 4.0, 1e-12);
  State fa, fb;
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  // The extra destruction (4 - 1) k_d e of zeta and of sp, to rounding of rates of order 1.
  EXPECT_NEAR(fb[StructuredZR::kZeta] - fa[StructuredZR::kZeta], -3 * 8 * e * y[StructuredZR::kZeta], 1e-12);
  EXPECT_LT((fb.head<6>() - fa.head<6>() + 3 * 8 * e * y.head<6>()).norm(), 1e-12 * y.head<6>().norm());
  fb.head<8>() = fa.head<8>();
  EXPECT_EQ((fb - fa).norm(), 0.0);  // nothing else moves
  y.head<6>() *= 0.0;  // a network that carries nothing: the floor 0.01 p_ref
  EXPECT_NEAR(law.pressure_break_factor(y, L), 100.0, 1e-10);
  EXPECT_EQ(law.pressure_break_factor(y, Mat3::Zero()), 1.0);  // at rest nothing breaks anyway
  // The steady state of shear with extra vorticity (s < 1, e > 0): the pressure of the network
  // is below p_ref there, a fixed point of (zeta, sp) in the factor, and a fixed point of the rate.
  Mat3 rotational = simple_shear(0.7);
  rotational(1, 0) = -0.3;
  const State y0 = without->steady_state(rotational, 0.6), y1 = with->steady_state(rotational, 0.6);
  ASSERT_LT(y0[StructuredZR::kZeta], 1.0);
  EXPECT_GT(law.pressure_break_factor(y1, rotational), 1.0);
  EXPECT_LT(y1[StructuredZR::kZeta], y0[StructuredZR::kZeta]);
  State f;
  with->rate(y1, rotational, Mat3::Zero(), f);
  EXPECT_LT(f.norm(), 1e-12 * y1.norm());
  // Turns: the network loses more with the key, and the reversal's loss grows against the
  // 90-degree turn's (the unloading feeds itself where the turn unloads most).
  const double a90 = 1 - zeta_min_after_turn(*without, 90), a180 = 1 - zeta_min_after_turn(*without, 180);
  const double b90 = 1 - zeta_min_after_turn(*with, 90), b180 = 1 - zeta_min_after_turn(*with, 180);
  std::printf("network_break_pressure_exponent = 1: loss after 90 / 180 degrees %.4g / %.4g -> %.4g / %.4g\n", a90, a180,
              b90, b180);
  EXPECT_GT(b90, a90);
  EXPECT_GT(b180, a180);
  EXPECT_GT(b180 / b90, 1.15 * (a180 / a90));  // 0.395/0.228 -> 0.578/0.274: 1.22 x
  EXPECT_THROW(structured({{"network_break_pressure_exponent", "-1"}}), InputError);
}

// The test law without and with the keys `extra` (whose steady simple shear must be the ZR
// one), and the steady state of the law with them in simple shear at g = 0.4, phi = 0.6.
struct KeyPair {
  std::unique_ptr<Model> without, with;
  Mat3 L;
  State y;
};

KeyPair key_pair(std::map<std::string, std::string> keys, const std::map<std::string, std::string>& extra) {
  KeyPair k;
  k.without = structured(keys);
  for (const auto& [key, value] : extra) keys[key] = value;
  k.with = structured(keys);
  expect_steady_simple_shear_is_zr(*k.with);
  k.L = simple_shear(0.4);
  k.y = k.with->steady_state(k.L, 0.6);
  return k;
}

// network_extension_stiffness K_e: where the fabric that carries the load points along the
// extension (s < 0) the network's pressure falls at K_e g (-s), its structural stress at the
// relative rate K_e g (-s)/p_n. Checked through rate() against that formula (a fabric turned
// half away, s = -0.5; an unloaded network at the floor 0.01 p_ref), nothing where s >= 0
// (steady simple shear and the turn by 90 degrees, whose fabric never points along the
// extension), and in runs: a reversal loses more of its pressure, and with nu = 1 (contacts
// opening as the network unloads) more of its network.
TEST(StructuredZR, AStretchedNetworkUnloadsAtTheContactStiffness) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}};
  auto pair = key_pair(keys, {{"network_extension_stiffness", "500"}});
  keys["network_extension_stiffness"] = "500";
  const auto &without = pair.without, &with = pair.with;
  const auto& law = dynamic_cast<const StructuredZR&>(*with);
  const double g = 0.4;
  const Mat3 L = pair.L;
  State y = pair.y;
  EXPECT_EQ(law.extension_rate(y, L), 0.0);
  State fa, fb;
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_EQ((fb - fa).norm(), 0.0);  // s = 1: the law without the key, bit for bit
  const double p_n = -(y[0] + y[1] + y[2]) / 3.0;  // h = 1: the steady p_ref
  ASSERT_GT(p_n, 0.0);
  y.segment<6>(StructuredZR::kFabric) *= -0.5;  // s = -0.5 (the alignment is linear in the fabric)
  ASSERT_NEAR(law.alignment(y, L), -0.5, 1e-12);
  const double x = law.extension_rate(y, L);
  EXPECT_NEAR(x, 500 * g * 0.5 / p_n, 1e-12 * x);
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_LT((fb.head<6>() - fa.head<6>() + x * y.head<6>()).norm(), 1e-12 * fa.head<6>().norm());
  // The pressure the network carries falls at K_e g (-s) = 100, whatever it is: linear unloading.
  EXPECT_NEAR(-(fb[0] + fb[1] + fb[2] - fa[0] - fa[1] - fa[2]) / 3.0, -500 * g * 0.5, 1e-9);
  fb.head<6>() = fa.head<6>();
  EXPECT_EQ((fb - fa).norm(), 0.0);  // nothing else moves, the network density neither
  y.head<6>() *= 0.0;  // a network that carries nothing: the floor 0.01 p_ref
  EXPECT_NEAR(law.extension_rate(y, L), 500 * g * 0.5 / (0.01 * p_n), 1e-9 * law.extension_rate(y, L));
  EXPECT_EQ(law.extension_rate(y, Mat3::Zero()), 0.0);  // at rest nothing is stretched
  // Turns: by 90 degrees the fabric is never anti-aligned (the same network to the
  // integrator's tolerance); a reversal loses more of its pressure, the same network; with
  // nu = 1 the unloaded network opens: more of it is lost than with nu = 1 alone.
  const double a90 = zeta_min_after_turn(*without, 90), b90 = zeta_min_after_turn(*with, 90);
  const auto a = reversal_numbers(*without, 0.1, 100.0, 140.0), b = reversal_numbers(*with, 0.1, 100.0, 140.0);
  keys["network_break_pressure_exponent"] = "1";
  const auto c = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  keys["network_extension_stiffness"] = "0";
  const auto d = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  std::printf("network_extension_stiffness = 500: zeta_min after 90 degrees %.6g -> %.6g; reversal p_min/p_ss %.4g -> "
              "%.4g, zeta_min %.4g -> %.4g; with nu = 1: zeta_min %.4g -> %.4g\n",
              a90, b90, a.p_min / a.p_ss, b.p_min / b.p_ss, a.zeta_min, b.zeta_min, d.zeta_min, c.zeta_min);
  EXPECT_NEAR(b90, a90, 1e-6);
  EXPECT_LT(b.p_min / b.p_ss, 0.5 * a.p_min / a.p_ss);
  EXPECT_NEAR(b.zeta_min, a.zeta_min, 1e-6);
  EXPECT_LT(c.zeta_min, d.zeta_min - 0.05);
  // network_extension_opening chi: the network loses chi x zeta on top, nothing else moves.
  keys = {{"network_break", "8"}, {"network_build", "4"}, {"network_extension_stiffness", "500"}};
  auto kept = structured(keys);
  keys["network_extension_opening"] = "0.5";
  auto opened = structured(keys);
  y = with->steady_state(L, 0.6);
  y.segment<6>(StructuredZR::kFabric) *= -0.5;
  kept->rate(y, L, Mat3::Zero(), fa);
  opened->rate(y, L, Mat3::Zero(), fb);
  EXPECT_NEAR(fb[StructuredZR::kZeta] - fa[StructuredZR::kZeta], -0.5 * x * y[StructuredZR::kZeta], 1e-12);
  fb[StructuredZR::kZeta] = fa[StructuredZR::kZeta];
  EXPECT_EQ((fb - fa).norm(), 0.0);
  const auto o = reversal_numbers(*opened, 0.1, 100.0, 140.0);
  std::printf("network_extension_opening = 0.5: reversal zeta_min %.4g -> %.4g\n", b.zeta_min, o.zeta_min);
  EXPECT_LT(o.zeta_min, b.zeta_min - 0.05);
  EXPECT_NEAR(zeta_min_after_turn(*opened, 90), b90, 1e-6);  // never stretched: the same network
  EXPECT_THROW(structured({{"network_extension_stiffness", "-1"}}), InputError);
  EXPECT_THROW(structured({{"network_extension_opening", "1.5"}}), InputError);
}

// network_load_opening k_u, network_load_exponent kappa_u: where the network holds more contacts
// than its load supports, zeta > Psi = min(1, (p_n/p_ref)^kappa_u), they open at k_u g (zeta - Psi).
// The rate against that formula (from the state's own p_n and the steady p_ref), zero where the
// network is at or below Psi and at rest, nothing but zeta moving; steady simple shear the ZR one;
// an unloaded network loses contacts down to what its load supports; bad values refused.
TEST(StructuredZR, ContactsTheLoadDoesNotSupportOpen) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}};
  auto pair = key_pair(keys, {{"network_load_opening", "20"}, {"network_load_exponent", "0.25"}});
  keys["network_load_opening"] = "20";
  const auto &without = pair.without, &with = pair.with;
  const auto& law = dynamic_cast<const StructuredZR&>(*with);
  const double g = 0.4;
  const Mat3 L = pair.L;
  State y = pair.y;
  const double p_ref = -(y[0] + y[1] + y[2]) / 3.0;  // steady simple shear: p_n = p_ref, zeta = 1
  ASSERT_GT(p_ref, 0.0);
  EXPECT_NEAR(law.supported_density(y, L), 1.0, 1e-12);
  EXPECT_LT(law.load_opening_rate(y, L), 1e-12);
  // The network unloaded to 1/16 of its steady pressure: it supports 16^-0.25 = 1/2 of its contacts.
  y.head<6>() /= 16.0;
  EXPECT_NEAR(law.supported_density(y, L), 0.5, 1e-12);
  const double rate = law.load_opening_rate(y, L);
  EXPECT_NEAR(rate, 20 * g * (1.0 - 0.5), 1e-12);
  State fa, fb;
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_NEAR(fb[StructuredZR::kZeta] - fa[StructuredZR::kZeta], -rate, 1e-12);
  fb[StructuredZR::kZeta] = fa[StructuredZR::kZeta];
  EXPECT_EQ((fb - fa).norm(), 0.0);  // nothing else moves
  // At or below what the load supports, and at rest: no opening, and none created by it.
  y[StructuredZR::kZeta] = 0.4;
  EXPECT_EQ(law.load_opening_rate(y, L), 0.0);
  without->rate(y, L, Mat3::Zero(), fa);
  with->rate(y, L, Mat3::Zero(), fb);
  EXPECT_EQ((fb - fa).norm(), 0.0);
  y[StructuredZR::kZeta] = 1.0;
  EXPECT_EQ(law.load_opening_rate(y, Mat3::Zero()), 0.0);
  // Without a rigidity threshold a network that carries nothing supports no contacts; with one,
  // zeta_c of them (the rigidity relation inverted), and half its load supports zeta_c + (1 - zeta_c) / 2^kappa_u.
  y.head<6>() *= 0.0;
  EXPECT_EQ(law.supported_density(y, L), 0.0);
  keys["network_load_exponent"] = "0.25";
  keys["network_rigidity"] = "0.5";
  auto rigid = structured(keys);
  const auto& rigid_law = dynamic_cast<const StructuredZR&>(*rigid);
  EXPECT_EQ(rigid_law.supported_density(y, L), 0.5);
  y = pair.y;
  y[StructuredZR::kZeta] = 0.75;  // h = 1/2: carries half the steady pressure
  EXPECT_NEAR(rigid_law.supported_density(y, L), 0.5 + 0.5 * std::pow(0.5, 0.25), 1e-12);
  keys.erase("network_rigidity");
  // A reversal unloads this network to half its pressure while it keeps 0.6 of its contacts: with
  // kappa_u = 1 that is more than the load supports, and it loses more contacts; zeta >= 0 is kept
  // (the term vanishes at zeta = Psi > 0).
  keys["network_load_exponent"] = "1";
  const auto a = reversal_numbers(*without, 0.1, 100.0, 140.0), b = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0);
  std::printf("network_load_opening = 20, exponent 1: reversal p_min/p_ss %.4g -> %.4g, zeta_min %.4g -> %.4g\n",
              a.p_min / a.p_ss, b.p_min / b.p_ss, a.zeta_min, b.zeta_min);
  EXPECT_LT(b.zeta_min, a.zeta_min - 0.02);
  EXPECT_GT(b.zeta_min, 0.0);
  // With a rigidity threshold and the extension's unloading a reversal empties the network's
  // load: the network must still come back to its steady state under the new shear. Had an
  // unloaded network a support below zeta_c (in a first form, 0.01^kappa_u = 0.63 < zeta_c = 0.8),
  // a network below zeta_c would carry nothing and never carry load again (zeta stayed at 0.74,
  // p at 0); supporting zeta_c, creation takes it past zeta_c and it recovers.
  const auto trap = reversal_numbers(*structured({{"network_break", "8"}, {"network_build", "4"},
                                                  {"network_rigidity", "0.8"}, {"network_extension_stiffness", "500"},
                                                  {"network_load_opening", "10"}, {"network_load_exponent", "0.1"}}),
                                     0.1, 100.0, 400.0);
  std::printf("with zeta_c 0.8 and K_e 500: reversal p_min/p_ss %.3g, zeta_min %.3g; after strain 30 p/p_ss %.6g, "
              "zeta %.6g\n", trap.p_min / trap.p_ss, trap.zeta_min, trap.p_end / trap.p_ss, trap.zeta_end);
  EXPECT_LT(trap.zeta_min, 0.8);  // the network did fall below its rigidity threshold
  EXPECT_NEAR(trap.p_end / trap.p_ss, 1.0, 1e-3);
  EXPECT_NEAR(trap.zeta_end, 1.0, 1e-3);
  EXPECT_THROW(structured({{"network_load_opening", "-1"}}), InputError);
  EXPECT_THROW(structured({{"network_load_opening", "1"}, {"network_load_exponent", "0"}}), InputError);
}

// network_rigidity_jamming phi_J: zeta_c(phi) = zeta_c / (1 + exp(-(phi - phi_J)/w)). The
// threshold against its formula; a reversal well below phi_J keeps a pressure while its network
// is below zeta_c (the constant threshold gives exactly 0 there), well above it the pressure
// is 0 as with the constant threshold; phi_J = 0 is the law without the key, bit for bit.
TEST(StructuredZR, BelowJammingTheStressFollowsTheContacts) {
  std::map<std::string, std::string> keys = {{"network_break", "8"}, {"network_build", "4"}, {"network_rigidity", "0.7"}};
  auto constant = structured(keys);
  keys["network_rigidity_jamming"] = "0.6";
  keys["network_rigidity_jamming_width"] = "0.005";
  auto jamming = structured(keys);
  const auto& law = dynamic_cast<const StructuredZR&>(*jamming);
  EXPECT_NEAR(law.rigidity_threshold(0.6), 0.35, 1e-15);
  EXPECT_NEAR(law.rigidity_threshold(0.58), 0.7 / (1 + std::exp(4.0)), 1e-15);
  EXPECT_NEAR(law.rigidity_threshold(0.62), 0.7 / (1 + std::exp(-4.0)), 1e-15);
  EXPECT_EQ(dynamic_cast<const StructuredZR&>(*constant).rigidity_threshold(0.58), 0.7);
  expect_steady_simple_shear_is_zr(*jamming);
  const auto below_c = reversal_numbers(*constant, 0.1, 100.0, 140.0, 0.58);
  const auto below_j = reversal_numbers(*jamming, 0.1, 100.0, 140.0, 0.58);
  const auto above_c = reversal_numbers(*constant, 0.1, 100.0, 140.0, 0.62);
  const auto above_j = reversal_numbers(*jamming, 0.1, 100.0, 140.0, 0.62);
  std::printf("phi 0.58: zeta_min %.4g, p_min/p_ss %.4g (constant zeta_c) -> %.4g; phi 0.62: zeta_min %.4g, %.4g -> %.4g\n",
              below_c.zeta_min, below_c.p_min / below_c.p_ss, below_j.p_min / below_j.p_ss, above_c.zeta_min,
              above_c.p_min / above_c.p_ss, above_j.p_min / above_j.p_ss);
  // zeta's history does not depend on the threshold (nothing else keys on it here): equal to
  // the integrator's tolerance (its steps follow the stress too).
  EXPECT_NEAR(below_j.zeta_min, below_c.zeta_min, 1e-6);
  ASSERT_LT(below_c.zeta_min, 0.7);
  EXPECT_EQ(below_c.p_min, 0.0);
  EXPECT_GT(below_j.p_min, 0.1 * below_j.p_ss);
  ASSERT_LT(above_c.zeta_min, law.rigidity_threshold(0.62));
  EXPECT_EQ(above_j.p_min, 0.0);
  keys["network_rigidity_jamming"] = "0";
  const auto off = reversal_numbers(*structured(keys), 0.1, 100.0, 140.0, 0.58);
  EXPECT_EQ(off.p_min, below_c.p_min);
  EXPECT_EQ(off.zeta_min, below_c.zeta_min);
  EXPECT_EQ(off.strain_p90, below_c.strain_p90);
  EXPECT_THROW(structured({{"network_rigidity_jamming", "0.6"}}), InputError);  // needs network_rigidity
  EXPECT_THROW(structured({{"network_rigidity", "0.7"}, {"network_rigidity_jamming", "0.6"},
                           {"network_rigidity_jamming_width", "0"}}),
               InputError);
}

TEST(StructuredZR, ReversalCollapsesNetworkAndPressureThenRebuildsOverStrainOfOrderOne) {
  auto s = structured();
  auto z = zr_dense();
  const double g = 0.1;
  const auto r = reversal_numbers(*s, g, 100.0, 160.0);
  const auto rz = reversal_numbers(*z, g, 100.0, 160.0);
  std::printf("structured: p_ss %.4g p_min %.4g at strain %.3g, zeta_min %.3g, fabric flip %.3g, p90 %.3g, sxy0 %.3g\n",
              r.p_ss, r.p_min, r.strain_p_min, r.zeta_min, r.strain_fabric_flip, r.strain_p90, r.strain_sxy_zero);
  // The ZR law: the trace equation is even in D, so the pressure does not move (to rounding).
  EXPECT_NEAR(rz.p_min, rz.p_ss, 1e-12 * rz.p_ss);
  // Synthetic parameters beta = 20, k_d = 20, k_b = 2: the fabric turns at strain ln2/beta
  // ~ 0.035 (plus the rotation lag); meanwhile misfit e ~ 2 g e^{-beta strain} destroys the
  // network by ~exp(-2 k_d/beta) = e^-2: zeta and p fall below 30 % of steady, at a strain
  // of order 0.1-0.5, and rebuild over 1/k_b = 0.5 strain (90 %: a few tenths to 2).
  EXPECT_LT(r.p_min, 0.3 * r.p_ss);
  EXPECT_LT(r.zeta_min, 0.3);
  EXPECT_GT(r.strain_fabric_flip, 0.01);
  EXPECT_LT(r.strain_fabric_flip, 0.1);
  EXPECT_GT(r.strain_p_min, 0.05);
  EXPECT_LT(r.strain_p_min, 0.6);
  EXPECT_GT(r.strain_p90, 0.5);
  EXPECT_LT(r.strain_p90, 3.0);
  EXPECT_LT(r.strain_sxy_zero, 0.5);
}

// Samples every `dt` of the model along `path` from the state y0 (CVODE at rtol 1e-10).
std::vector<std::pair<double, State>> run_from(const Model& m, const LoadingPath& path, State y, double dt) {
  auto integrator = create_integrator(method("cvode", 1e-2, 1e-10), m, path);
  std::vector<std::pair<double, State>> out = {{0.0, y}};
  for (double t = 0; t + dt <= path.end_time() + 1e-12; t += dt) {
    integrator->advance(m, y, t, t + dt, path);
    out.emplace_back(t + dt, y);
  }
  return out;
}

// The full law at the study's B1 values (examples/structure/README.md) on the dense law.
std::unique_ptr<Model> structured_full(std::map<std::string, std::string> extra = {}) {
  std::map<std::string, std::string> kv = {{"fabric_rate", "18.6"}, {"fabric_amplitude", "0.0973"}, {"network_build", "111"},
                     {"network_break", "7.6"}, {"network_break_exponent", "2.44"}, {"network_fabric_rate", "0.784"},
                     {"network_creation_alignment", "1.48"}, {"network_viscous", "5.61"},
                     {"network_alignment", "0.207"}, {"network_viscous_floor", "0.05"}, {"fabric_renewal", "0.189"}};
  for (const auto& [k, v] : extra) kv[k] = v;
  return structured(kv);
}

TEST(StructuredZR, AFabricLargerThanSteadyStaysInTheDomain) {
  // A measured fabric 2.6 times its steady magnitude, aligned with the steady one: the raw
  // alignment is 2.6. Unclipped, the misfit 2 g ((1 - s)/2)^r turned negative, destruction
  // became creation and the stress relaxation rate r + k_d e negative (zeta grew to ~570 and
  // the stress to 1e16). Clipped, nothing is destroyed or created at zeta = 1.
  const double g = 0.1;
  const Mat3 L = simple_shear(g);
  for (const bool load_bearing : {false, true}) {
    SCOPED_TRACE(load_bearing ? "load-bearing fabric" : "measured fabric drives the network");
    auto s = load_bearing ? structured_full() : structured_full({{"network_fabric_rate", "0"}});
    const auto& law = dynamic_cast<const StructuredZR&>(*s);
    State y0 = s->steady_state(L, 0.6);
    const State ys = y0;
    y0.segment<6>(StructuredZR::kFabric) *= 2.6;
    if (load_bearing) y0.segment<6>(StructuredZR::kNetworkFabric) *= 2.6;
    EXPECT_NEAR(law.raw_alignment(y0, L), 2.6, 1e-12);
    EXPECT_EQ(law.alignment(y0, L), 1.0);
    EXPECT_EQ(law.misfit(y0, L), 0.0);
    ShearProtocol p{"startup", g, 1.0, 100.0};  // strain 10
    const auto run = run_from(*s, *make_shear_path(p), y0, 0.5);
    const Mat3 steady = s->stress(ys, L);
    double ds = 0, dz = 0, zmin = 1;
    for (const auto& [t, y] : run) {
      ds = std::max(ds, (s->stress(y, L) - steady).norm());
      dz = std::max(dz, std::abs(y[StructuredZR::kZeta] - 1.0));
      zmin = std::min(zmin, y[StructuredZR::kZeta]);
      EXPECT_GE(law.misfit(y, L), 0.0) << t;
      EXPECT_LE(y[StructuredZR::kZeta], 1.0 + 1e-9) << t;
      EXPECT_NO_THROW(law.check_admissible(y, "at t = " + std::to_string(t)));
    }
    std::printf("%s: max |sigma - steady| / |steady| %.2e, max |zeta - 1| %.2e\n",
                load_bearing ? "load-bearing" : "measured", ds / steady.norm(), dz);
    if (!load_bearing) {
      // The fast fabric (beta = 18.6) decays before it turns (Jaumann rotation 1/2 per unit
      // strain): the raw alignment stays above 1, zeta and sp at their steady fixed point
      // (rates exactly 0), so CVODE at rtol 1e-10 moves them by rounding only.
      EXPECT_LT(ds, 1e-8 * steady.norm());
      EXPECT_LT(dz, 1e-10);
      EXPECT_GT(law.raw_alignment(run.back().second, L), 1.0);
    } else {
      // The slow load-bearing fabric (beta_n = 0.78 < 1) turns while it decays: its excess
      // swings past the compression axis, the alignment dips below 1 and some contacts
      // break, a real transient of the law, bounded: zeta stays in [0, 1], the stress within
      // a fraction of the steady one, and both return.
      EXPECT_GT(zmin, 0.5);
      EXPECT_LT(ds, 0.5 * steady.norm());
    }
    EXPECT_LT((run.back().second - ys).segment<6>(StructuredZR::kFabric).norm(), 1e-3 * ys.segment<6>(StructuredZR::kFabric).norm() + 1e-6);
  }

  // Anti-aligned (the same fabric after a reversal): the raw alignment -2.6 is clipped to -1,
  // so the misfit is at most 2 g: destruction at the rate of a steady fabric's reversal.
  auto s = structured_full();
  const auto& law = dynamic_cast<const StructuredZR&>(*s);
  State yr = s->steady_state(L, 0.6);
  const Mat3 steady = s->stress(yr, L);
  yr.segment<6>(StructuredZR::kFabric) *= 2.6;
  yr.segment<6>(StructuredZR::kNetworkFabric) *= 2.6;
  EXPECT_NEAR(law.raw_alignment(yr, simple_shear(-g)), -2.6, 1e-12);
  EXPECT_NEAR(law.misfit(yr, simple_shear(-g)), 2 * g, 1e-15);
  ShearProtocol rev{"startup", -g, 1.0, 100.0};
  const auto r = run_from(*s, *make_shear_path(rev), yr, 0.5);
  double smax = 0;
  for (const auto& [t, y] : r) {
    EXPECT_GE(y[StructuredZR::kZeta], -1e-9) << t;
    EXPECT_LE(y[StructuredZR::kZeta], 1.0 + 1e-9) << t;
    smax = std::max(smax, s->stress(y, simple_shear(-g)).norm());
  }
  // Bounded by the steady stress (the production is at most the steady one, the relaxation
  // at least the ZR one) up to the initial stress: a factor 1.5 of margin.
  EXPECT_LT(smax, 1.5 * steady.norm());
  EXPECT_NEAR(s->stress(r.back().second, simple_shear(-g))(0, 1), -steady(0, 1), 1e-3 * steady.norm());
}

TEST(StructuredZR, AStateOutsideTheDomainIsAnErrorNamingTheVariable) {
  auto s = structured_full();
  const auto& law = dynamic_cast<const StructuredZR&>(*s);
  State y = s->steady_state(simple_shear(0.1), 0.6);
  EXPECT_NO_THROW(law.check_admissible(y, "in run 'x' at t = 1"));
  State bad = y;
  bad[StructuredZR::kZeta] = -0.2;
  try {
    law.check_admissible(bad, "in run 'reversal s01' at t = 12.5");
    ADD_FAILURE() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("zeta = -0.2"), std::string::npos) << m;
    EXPECT_NE(m.find("run 'reversal s01' at t = 12.5"), std::string::npos) << m;
  }
  bad = y;
  bad.segment<6>(StructuredZR::kFabric) << 0.7, -0.35, -0.35, 0.2, 0, 0;  // |a| = 0.93 > sqrt(2/3)
  EXPECT_THROW(law.check_admissible(bad, "t = 0"), NumericalError);
  bad = y;
  bad.segment<6>(StructuredZR::kNetworkFabric) *= 20;
  EXPECT_THROW(law.check_admissible(bad, "t = 0"), NumericalError);
  // A steady fabric larger than a fabric of contacts can be is refused at construction.
  EXPECT_THROW(structured({{"fabric_amplitude", "1.2"}}), InputError);
}

TEST(StructuredZR, ImplicitAndCvodeAgreeOnEveryProtocol) {
  // c4 constant (n4 = 0): with c4 ~ 1/g the oscillatory path makes -(dc4/dt) D singular at
  // every zero crossing of the rate, for the ZR law as for this one.
  for (const char* m : {"0", "1"}) {
  SCOPED_TRACE(std::string("network_viscous = ") + m);
  auto s = structured({{"network_rest", "0.5"}, {"c4", "0.02"}, {"n4", "0"}, {"network_viscous", m},
                       {"network_cooperative", std::string(m) == "1" ? "0.8" : "0"},
                       {"network_alignment", std::string(m) == "1" ? "2" : "0"},
                       {"network_fabric_rate", std::string(m) == "1" ? "5" : "0"},
                       {"network_creation_alignment", std::string(m) == "1" ? "1" : "0"},
                       {"fabric_renewal", std::string(m) == "1" ? "0.3" : "0"}});
  for (const char* kind : {"startup", "reversal", "cessation", "oscillatory"}) {
    ShearProtocol p{kind, 1.5, 1.3, 4.0};
    p.amplitude = 2.0;
    p.frequency = 0.7;
    const auto path = make_shear_path(p);
    const auto imp = run_point(*s, *path, InitialState::rest, 0.6, method("implicit", 5e-4), 0.1);
    const auto cvo = run_point(*s, *path, InitialState::rest, 0.6, method("cvode", 1e-2, 1e-11), 0.1);
    ASSERT_EQ(imp.samples.size(), cvo.samples.size()) << kind;
    double scale = 0, es = 0, ez = 0;
    for (std::size_t i = 0; i < imp.samples.size(); ++i) {
      scale = std::max(scale, cvo.samples[i].sigma.norm());
      es = std::max(es, (imp.samples[i].sigma - cvo.samples[i].sigma).norm());
      const auto n = imp.samples[i].y.size() - 6;  // phi, zeta and the fabrics
      ez = std::max(ez, (imp.samples[i].y.tail(n) - cvo.samples[i].y.tail(n)).norm());
    }
    std::printf("%s: stress %.2e internal %.2e\n", kind, es / scale, ez);
    // SDIRK2 at h = 5e-4 with rates up to beta g ~ 60 (h beta g ~ 0.03): error ~ (h r)^2/...,
    // measured ~1e-6; CVODE at 1e-11 is the reference.
    EXPECT_LT(es / scale, 1e-5) << kind;
    EXPECT_LT(ez, 1e-5) << kind;
  }
  }
}

}  // namespace
}  // namespace grainflow::testing

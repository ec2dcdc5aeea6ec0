// Independent integration paths agree: exact vs implicit vs CVODE on every protocol; the
// measured order of implicit; objectivity; the consistent tangent.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "constitutive/stress_update.h"
#include "helpers.h"

namespace grainflow::testing {
namespace {

std::unique_ptr<Model> reference_model() { return jeffreys(0.3, 2.0, -0.5, 0.4, 2.0, 3.0); }

ShearProtocol protocol(const std::string& kind) {
  ShearProtocol p{kind, 1.5, 1.3, 4.0};
  p.amplitude = 2.0;
  p.frequency = 0.7;
  return p;
}

TEST(Integrators, ExactImplicitCvodeAgreeOnEveryProtocol) {
  auto model = reference_model();
  for (const char* kind : {"startup", "steady", "reversal", "cessation", "oscillatory"}) {
    const ShearProtocol p = protocol(kind);
    const auto path = make_shear_path(p);
    const InitialState init = std::string(kind) == "steady" ? InitialState::steady : InitialState::rest;
    // Reference: exact (matrix exponential; Magnus with a fine step for oscillatory).
    const auto ref = run_point(*model, *path, init, 0.6, method("exact", 1e-3), 0.1);
    const auto imp = run_point(*model, *path, init, 0.6, method("implicit", 1e-3), 0.1);
    const auto cvo = run_point(*model, *path, init, 0.6, method("cvode", 1e-2, 1e-11), 0.1);
    ASSERT_EQ(ref.samples.size(), imp.samples.size()) << kind;
    ASSERT_EQ(ref.samples.size(), cvo.samples.size()) << kind;
    double scale = 0;
    for (const auto& s : ref.samples) scale = std::max(scale, s.sigma.norm());
    // SDIRK2 at h = 1e-3 (rates <= 2 pi f A ~ 9): error ~ 1e-6 relative; CVODE at 1e-11: ~1e-9.
    EXPECT_LT(max_rel_diff(ref.samples, imp.samples, scale), 3e-6) << kind;
    EXPECT_LT(max_rel_diff(ref.samples, cvo.samples, scale), 1e-8) << kind;
  }
}

double error_at(const Model& model, const LoadingPath& path, InitialState init, double dt, const PointRun& ref) {
  const auto run = run_point(model, path, init, 0.6, method("implicit", dt), 0.5);
  double e = 0;
  for (std::size_t i = 0; i < run.samples.size(); ++i) e = std::max(e, (run.samples[i].sigma - ref.samples[i].sigma).norm());
  return e;
}

TEST(Integrators, ImplicitIsSecondOrder) {
  auto model = reference_model();
  for (const char* kind : {"reversal", "oscillatory"}) {
    const ShearProtocol p = protocol(kind);
    const auto path = make_shear_path(p);
    const auto ref = run_point(*model, *path, InitialState::rest, 0.6, method("cvode", 1e-2, 1e-13), 0.5);
    const double e1 = error_at(*model, *path, InitialState::rest, 0.02, ref);
    const double e2 = error_at(*model, *path, InitialState::rest, 0.01, ref);
    const double e3 = error_at(*model, *path, InitialState::rest, 0.005, ref);
    const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
    EXPECT_NEAR(o1, 2.0, 0.15) << kind << " e=" << e1 << "," << e2;
    EXPECT_NEAR(o2, 2.0, 0.15) << kind << " e=" << e2 << "," << e3;
  }
}

TEST(Integrators, MagnusIsFourthOrderOnOscillatory) {
  auto model = reference_model();
  const ShearProtocol p = protocol("oscillatory");
  const auto path = make_shear_path(p);
  const auto ref = run_point(*model, *path, InitialState::rest, 0.6, method("cvode", 1e-2, 1e-13), 0.5);
  auto err = [&](double dt) {
    const auto run = run_point(*model, *path, InitialState::rest, 0.6, method("exact", dt), 0.5);
    double e = 0;
    for (std::size_t i = 0; i < run.samples.size(); ++i) e = std::max(e, (run.samples[i].sigma - ref.samples[i].sigma).norm());
    return e;
  };
  const double e1 = err(0.1), e2 = err(0.05);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.3) << e1 << " " << e2;
}

// Simple shear seen by an observer turning at rate w about z: x* = Q(t) x, so
// L* = Q L Q^T + Qdot Q^T, and an objective law must give sigma* = Q sigma Q^T.
class RotatedShear final : public LoadingPath {
 public:
  RotatedShear(double g, double w, double end) : g_(g), w_(w), end_(end) {}
  static Mat3 Q(double a) {
    Mat3 q = Mat3::Identity();
    q(0, 0) = q(1, 1) = std::cos(a);
    q(0, 1) = -std::sin(a);
    q(1, 0) = std::sin(a);
    return q;
  }
  Mat3 L(double t) const override {
    Mat3 Om = Mat3::Zero();
    Om(0, 1) = -w_;
    Om(1, 0) = w_;
    return Q(w_ * t) * simple_shear(g_) * Q(w_ * t).transpose() + Om;
  }
  Mat3 Ldot(double t) const override {
    const double h = 1e-6;
    return (L(t + h) - L(t - h)) / (2 * h);
  }
  bool constant_on(double, double) const override { return false; }
  double end_time() const override { return end_; }

 private:
  double g_, w_, end_;
};

TEST(Objectivity, SuperposedRotationRotatesTheStressOnly) {
  auto model = reference_model();
  const double g = 1.5, w = 2.3, end = 3.0;
  ShearProtocol p{"startup", g, 1.0, end};
  const auto plain = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method("cvode", 1e-2, 1e-12), 0.1);
  const RotatedShear rotated(g, w, end);
  // The rotated start-up begins with the jump from rest to L*(0).
  const auto rot = run_point(*model, rotated, InitialState::rest, 0.6, method("cvode", 1e-2, 1e-12), 0.1);
  ASSERT_EQ(plain.samples.size(), rot.samples.size());
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < plain.samples.size(); ++i) {
    const Mat3 q = RotatedShear::Q(w * plain.samples[i].t);
    err = std::max(err, (rot.samples[i].sigma - q * plain.samples[i].sigma * q.transpose()).norm());
    scale = std::max(scale, plain.samples[i].sigma.norm());
    EXPECT_NEAR(rot.samples[i].y[Model::kPhi], 0.6, 1e-14);  // nothing else changes
  }
  EXPECT_LT(err / scale, 1e-8);  // CVODE at rtol 1e-12
}

TEST(Objectivity, ThroughTheFileProtocolWithinInterpolationError) {
  auto model = reference_model();
  const double g = 1.5, w = 2.3, end = 3.0, dt_table = 1e-3;
  const RotatedShear rotated(g, w, end);
  const std::string file = ::testing::TempDir() + "/rotated_history.csv";
  {
    std::ofstream out(file);
    out << "t,Lxx,Lxy,Lxz,Lyx,Lyy,Lyz,Lzx,Lzy,Lzz\n";
    out.precision(17);
    for (int k = 0; k <= int(end / dt_table + 0.5); ++k) {
      const double t = k * dt_table;
      const Mat3 L = rotated.L(t);
      out << t;
      for (int i = 0; i < 9; ++i) out << "," << L(i / 3, i % 3);
      out << "\n";
    }
  }
  const auto path = read_history_file(file);
  ShearProtocol p{"startup", g, 1.0, end};
  const auto plain = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method("cvode", 1e-2, 1e-12), 0.1);
  const auto rot = run_point(*model, *path, InitialState::rest, 0.6, method("implicit", dt_table), 0.1);
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < plain.samples.size(); ++i) {
    const Mat3 q = RotatedShear::Q(w * plain.samples[i].t);
    err = std::max(err, (rot.samples[i].sigma - q * plain.samples[i].sigma * q.transpose()).norm());
    scale = std::max(scale, plain.samples[i].sigma.norm());
  }
  // Linear interpolation of L over 1e-3 (|L''| ~ w^2 g) and SDIRK2 at 1e-3: ~1e-6 relative.
  EXPECT_LT(err / scale, 1e-5);
}

TEST(StressUpdate, ConsistentTangentMatchesFiniteDifferences) {
  for (const bool dense : {false, true}) {
    auto model = dense ? create_model(material({{"Coefficient law", "dense"}, {"kappa", "0.5"}, {"c1", "0.2"},
                                                {"c2", "1"}, {"c3", "0.1"}, {"c4", "0.2"}, {"n2", "0.3"},
                                                {"n4", "-0.5"}, {"tau_f", "2"}}))
                       : reference_model();
    Mat3 L0 = simple_shear(1.2), L1 = simple_shear(1.0);
    L1(1, 0) = 0.3;
    L1(0, 0) = 0.1;
    L1(1, 1) = -0.1;
    const State y0 = model->steady_state(L0, 0.6);
    const double dt = 0.05;
    // Central differences with h = 1e-5: truncation ~1e-10, rounding ~1e-11 relative.
    EXPECT_LT(tangent_fd_error(*model, y0, L0, L1, dt), 1e-7) << (dense ? "dense" : "constant");
  }
}

TEST(StressUpdate, OneStepAgreesWithImplicitIntegrator) {
  auto model = reference_model();
  const Mat3 L = simple_shear(1.5);
  const State y0 = model->rest_state(0.6);
  State y = y0;
  for (int i = 0; i < 100; ++i) y = implicit_step(*model, y, L, L, 0.01);
  ShearProtocol p{"steady", 1.5, 1.0, 1.0};
  IntegrationSettings s = method("implicit", 0.01);
  const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, s, 1.0);
  // Same scheme, same steps: identical to rounding (the driver applies the start-up jump,
  // which for constant c4 leaves sigma_p unchanged).
  EXPECT_LT((y - run.samples.back().y).norm(), 1e-13 * y.norm());
}

// The tangent every method returns from the one integration step: exact and cvode
// differentiate their own steps, implicit its stage equations. All approximate the
// sensitivity of the exact solution d sigma(t1)/d L1; with a single step of dt = 0.02 the
// exact step (4th-order Magnus, error ~dt^5) and CVODE at 1e-11 (difference increment
// 1e-11^(1/3) ~ 2e-4: truncation ~1e-8, noise ~1e-11/2e-4 = 5e-8) agree to ~1e-7; SDIRK2's
// tangent carries its O(dt^2) ~ 4e-4 relative error of the step (rate ~1.5: (1.5 dt)^2 ~ 1e-3).
TEST(IntegrationStep, EveryMethodReturnsTheConsistentTangent) {
  auto model = reference_model();
  Mat3 L0 = simple_shear(1.2), L1 = simple_shear(1.0);
  L1(1, 0) = 0.3;
  L1(0, 0) = 0.1;
  L1(1, 1) = -0.1;
  const State y0 = model->steady_state(L0, 0.6);
  const double dt = 0.02;
  std::map<std::string, Tangent> t;
  for (const char* m : {"exact", "cvode", "implicit", "auto"}) {
    auto integrator = create_integrator(method(m, 1.0, 1e-11));
    State y = y0;
    ASSERT_TRUE(update_stress(*integrator, *model, y, L0, L1, dt, &t[m]).ok) << m;
  }
  const double scale = t["exact"].dsigma_dL.norm();
  EXPECT_LT((t["cvode"].dsigma_dL - t["exact"].dsigma_dL).norm() / scale, 1e-6);
  EXPECT_LT((t["implicit"].dsigma_dL - t["exact"].dsigma_dL).norm() / scale, 2e-3);
  EXPECT_EQ(t["auto"].dsigma_dL, t["exact"].dsigma_dL);  // auto is exact for this affine law
  // Only the asked columns are computed.
  Tangent xy;
  xy.columns = Tangent::shear_xy;
  auto integrator = create_integrator(method("implicit", 1.0));
  State y = y0;
  ASSERT_TRUE(update_stress(*integrator, *model, y, L0, L1, dt, &xy).ok);
  EXPECT_LT((xy.dsigma_dL.col(1) - t["implicit"].dsigma_dL.col(1)).norm(), 1e-12 * scale);
  EXPECT_EQ(xy.dsigma_dL.col(0).norm() + xy.dsigma_dL.rightCols(7).norm(), 0.0);
}

// With sub-steps inside one integration step (Time step < dt) the implicit tangent chains the
// sensitivities through the sub-steps: it must still be the derivative of the whole step.
TEST(IntegrationStep, ImplicitTangentChainsThroughSubsteps) {
  auto model = reference_model();
  const Mat3 L0 = simple_shear(1.2), L1 = simple_shear(-0.8);
  const State y0 = model->steady_state(L0, 0.6);
  const double dt = 0.1, h = 1e-5;
  auto integrator = create_integrator(method("implicit", dt / 7));
  Tangent tangent;
  State y = y0;
  ASSERT_TRUE(update_stress(*integrator, *model, y, L0, L1, dt, &tangent).ok);
  double err = 0;
  for (int k = 0; k < 9; ++k) {
    Mat3 E = Mat3::Zero();
    E(k / 3, k % 3) = h;
    State yp = y0, ym = y0;
    update_stress(*integrator, *model, yp, L0, L1 + E, dt);
    update_stress(*integrator, *model, ym, L0, L1 - E, dt);
    const Vec6 fd = (to_voigt(model->stress(yp, L1 + E)) - to_voigt(model->stress(ym, L1 - E))) / (2 * h);
    err = std::max(err, (fd - tangent.dsigma_dL.col(k)).norm());
  }
  // Central differences with h = 1e-5: truncation ~1e-10, rounding ~1e-11 relative.
  EXPECT_LT(err / tangent.dsigma_dL.norm(), 1e-7);
}

// A law whose rate blows up in finite time (dy/dt = y^2 on every stress component, so
// y(t) = y0 / (1 - y0 t); NaN beyond |y| = 1e3, where it stops meaning anything): a step
// across the blow-up fails, and the contract is that the step says so (ok = false, the state
// unchanged, a factor to shrink the step by) instead of throwing; the shrunk step succeeds.
class BlowUp final : public Model {
 public:
  std::string name() const override { return "blow_up"; }
  State steady_state(const Mat3&, double) const override { throw NumericalError("none"); }
  Mat3 stress(const State& y, const Mat3&) const override { return from_voigt(y.head<6>()); }
  void rate(const State& y, const Mat3&, const Mat3&, State& ydot) const override {
    ydot = State::Zero(7);
    ydot.head<6>() = y.head<6>().cwiseProduct(y.head<6>());
    if (y.head<6>().cwiseAbs().maxCoeff() > 1e3) ydot.head<6>().setConstant(NAN);
  }
  void jump(State&, const Mat3&, const Mat3&) const override {}
};

TEST(IntegrationStep, FailedStepReportsAScaleAndKeepsTheState) {
  const BlowUp model;
  State y0 = model.rest_state(0.6);
  y0.head<6>().setConstant(1.0);  // blow-up at t = 1
  for (const char* m : {"implicit", "cvode"}) {
    auto integrator = create_integrator(method(m, 10.0, 1e-8));
    State y = y0;
    const StepOutcome bad = update_stress(*integrator, model, y, Mat3::Zero(), Mat3::Zero(), 4.0);
    EXPECT_FALSE(bad.ok) << m;
    EXPECT_LT(bad.dt_scale, 1.0) << m;
    EXPECT_FALSE(bad.message.empty()) << m;
    EXPECT_EQ(y, y0) << m;
    const double dt = 4.0 * bad.dt_scale * bad.dt_scale * bad.dt_scale;  // 1/16 of the blow-up time
    const StepOutcome good = update_stress(*integrator, model, y, Mat3::Zero(), Mat3::Zero(), dt);
    EXPECT_TRUE(good.ok) << m << ": " << good.message;
    // SDIRK2 over one step of 1/16 at y ~ 1: error ~ (y dt)^3 ~ 2e-4; CVODE at 1e-8.
    EXPECT_NEAR(y[0], 1.0 / (1.0 - dt), std::string(m) == "cvode" ? 1e-6 : 1e-3) << m;
  }
}

// A finite-element solver integrates many points from the same time with one integrator:
// CVODE may continue its history only for the state it returned last.
TEST(IntegrationStep, CvodeContinuesOnlyItsOwnState) {
  auto model = reference_model();
  const Mat3 L = simple_shear(1.5);
  const State a0 = model->rest_state(0.6), b0 = model->steady_state(simple_shear(-1.0), 0.6);
  auto shared = create_integrator(method("cvode", 1.0, 1e-10));
  State a = a0, b = b0;
  for (int k = 0; k < 4; ++k) {
    const double t0 = 0.1 * k, t1 = 0.1 * (k + 1);
    const LinearVelocityGradient path(L, L, t0, t1);
    ASSERT_TRUE(shared->integrate(*model, a, t0, t1, path).ok);
    ASSERT_TRUE(shared->integrate(*model, b, t0, t1, path).ok);
  }
  for (const auto& [y, y0] : {std::pair<State, State>{a, a0}, {b, b0}}) {
    auto own = create_integrator(method("cvode", 1.0, 1e-10));
    State z = y0;
    for (int k = 0; k < 4; ++k) own->advance(*model, z, 0.1 * k, 0.1 * (k + 1), LinearVelocityGradient(L, L, 0.1 * k, 0.1 * (k + 1)));
    EXPECT_LT((y - z).norm(), 1e-8 * z.norm());  // two runs at 1e-10 with different restarts
  }
}

}  // namespace
}  // namespace grainflow::testing

namespace grainflow::testing {
namespace {

TEST(VolumeFraction, CompactionFollowsContinuity) {
  // Isotropic compaction L = -e I: dphi/dt = -phi tr D = 3 e phi, phi = phi0 exp(3 e t).
  auto model = reference_model();
  const double e = 0.01, end = 5.0, phi0 = 0.55;
  const auto path = make_tabulated_path({0.0, end}, {Mat3::Identity() * -e, Mat3::Identity() * -e});
  for (const char* m : {"exact", "implicit", "cvode"}) {
    const auto run = run_point(*model, *path, InitialState::rest, phi0, method(m, 1e-2, 1e-12), 1.0);
    // SDIRK2 at h = 1e-2 on a rate 3e = 0.03: relative error ~ (3e h)^2 3e t / 12 ~ 1e-10.
    EXPECT_NEAR(run.samples.back().y[Model::kPhi], phi0 * std::exp(3 * e * end), 1e-9) << m;
  }
}

}  // namespace
}  // namespace grainflow::testing

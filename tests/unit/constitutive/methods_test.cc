// Independent integration paths agree: exact vs implicit vs CVODE on every protocol; the
// measured order of implicit; objectivity; the consistent tangent.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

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
  for (int i = 0; i < 100; ++i) y = update_stress(*model, y, L, L, 0.01, false).y;
  ShearProtocol p{"steady", 1.5, 1.0, 1.0};
  IntegrationSettings s = method("implicit", 0.01);
  const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, s, 1.0);
  // Same scheme, same steps: identical to rounding (the driver applies the start-up jump,
  // which for constant c4 leaves sigma_p unchanged).
  EXPECT_LT((y - run.samples.back().y).norm(), 1e-13 * y.norm());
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

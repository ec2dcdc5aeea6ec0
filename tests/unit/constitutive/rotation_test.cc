// The rotation and rate-step protocols at the material point (docs/point.md): a rotation by
// 0 is the steady shear and by 180 degrees the reversal, to round-off; a rate step by 1 is
// the steady shear and by 0 the cessation; the law is objective under a fixed rotation of the
// whole history about e_y; long after a turn the stress is the steady stress turned with it.
#include <gtest/gtest.h>

#include <cmath>

#include "constitutive/point_driver/point_driver.h"
#include "helpers.h"

namespace grainflow::testing {
namespace {

std::unique_ptr<Model> law() { return jeffreys(0.1, 2, 0.5, 0.05, 1, 4); }

// Rotation about e_y taking e_x to (cos a, 0, sin a): the map from the flow direction before
// a turn by a to the one after it.
Mat3 about_y(double degrees) {
  double c, s;
  direction_of(degrees, c, s);
  Mat3 R = Mat3::Identity();
  R(0, 0) = c;
  R(2, 0) = s;
  R(0, 2) = -s;
  R(2, 2) = c;
  return R;
}

// A path seen in a frame turned by the fixed rotation R: L* = R L R^T (no spin: R is constant).
class TurnedPath final : public LoadingPath {
 public:
  TurnedPath(const LoadingPath& base, const Mat3& R) : base_(base), R_(R) {}
  Mat3 L(double t) const override { return R_ * base_.L(t) * R_.transpose(); }
  Mat3 L_before(double t) const override { return R_ * base_.L_before(t) * R_.transpose(); }
  Mat3 Ldot(double t) const override { return R_ * base_.Ldot(t) * R_.transpose(); }
  std::vector<double> jumps() const override { return base_.jumps(); }
  std::vector<double> breakpoints() const override { return base_.breakpoints(); }
  bool constant_on(double t0, double t1) const override { return base_.constant_on(t0, t1); }
  double end_time() const override { return base_.end_time(); }

 private:
  const LoadingPath& base_;
  Mat3 R_;
};

PointRun run(const ShearProtocol& p, InitialState init = InitialState::steady, const std::string& m = "exact") {
  return run_point(*law(), *make_shear_path(p), init, 0.6, method(m, 1e-2, 1e-12), 0.05);
}

ShearProtocol protocol(const std::string& kind) {
  ShearProtocol p{kind, 1.5, 2.0, 6.0};
  return p;
}

// Largest difference between two runs at equal sample times, over the largest stress.
double max_difference(const PointRun& a, const PointRun& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  double d = 0, scale = 0;
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
    EXPECT_EQ(a.samples[i].t, b.samples[i].t);
    d = std::max(d, (a.samples[i].sigma - b.samples[i].sigma).cwiseAbs().maxCoeff());
    d = std::max(d, (a.samples[i].L - b.samples[i].L).cwiseAbs().maxCoeff());
    scale = std::max(scale, b.samples[i].sigma.cwiseAbs().maxCoeff());
  }
  return d / scale;
}

TEST(ShearHistoryPoint, RotationByZeroIsTheSteadyShear) {
  ShearProtocol r = protocol("rotation");
  r.rotation_angle = 0;
  for (const char* m : {"exact", "implicit", "cvode"})
    EXPECT_EQ(max_difference(run(r, InitialState::rest, m), run(protocol("steady"), InitialState::rest, m)), 0.0) << m;
}

TEST(ShearHistoryPoint, RotationBy180IsTheReversal) {
  ShearProtocol r = protocol("rotation");
  r.rotation_angle = 180;
  // L is the same matrix (cos and sin of 180 degrees are exact), so the runs agree bit for
  // bit; 1e-15 allows a different order of operations in a future integrator.
  for (const char* m : {"exact", "implicit", "cvode"})
    EXPECT_LE(max_difference(run(r, InitialState::steady, m), run(protocol("reversal"), InitialState::steady, m)), 1e-15)
        << m;
  const auto a = summarize(run(r).samples, r), b = summarize(run(protocol("reversal")).samples, protocol("reversal"));
  EXPECT_DOUBLE_EQ(a.strain_to_zero_crossing, b.strain_to_zero_crossing);
  EXPECT_DOUBLE_EQ(a.jump_sxy, b.jump_sxy);
  EXPECT_TRUE(std::isfinite(a.strain_to_zero_crossing));
}

TEST(ShearHistoryPoint, RateStepByOneIsSteadyAndByZeroIsCessation) {
  ShearProtocol r = protocol("rate_step");
  r.rate_factor = 1;
  EXPECT_EQ(max_difference(run(r), run(protocol("steady"))), 0.0);
  r.rate_factor = 0;
  EXPECT_EQ(max_difference(run(r), run(protocol("cessation"))), 0.0);
  // A step up by 3: L after the switch is 3 L before it.
  r.rate_factor = 3;
  const auto path = make_shear_path(r);
  EXPECT_EQ(path->jumps(), std::vector<double>{2.0});
  EXPECT_EQ(path->L(2.0)(0, 1), 4.5);
  EXPECT_EQ(path->L_before(2.0)(0, 1), 1.5);
}

// Objectivity: the whole rotation history turned by a fixed R about e_y (the vorticity-free
// plane of the turn) gives R sigma R^T. Tolerance: round-off of the rotated products, 1e-12
// of the largest stress.
TEST(ShearHistoryPoint, TurnedHistoryTurnsTheStress) {
  ShearProtocol r = protocol("rotation");
  for (double theta : {45.0, 90.0, 135.0}) {
    r.rotation_angle = theta;
    const auto base = make_shear_path(r);
    for (double alpha : {-theta, 30.0}) {
      const Mat3 R = about_y(alpha);
      const TurnedPath turned(*base, R);
      const auto a = run_point(*law(), *base, InitialState::steady, 0.6, method("exact"), 0.05);
      const auto b = run_point(*law(), turned, InitialState::steady, 0.6, method("exact"), 0.05);
      ASSERT_EQ(a.samples.size(), b.samples.size());
      double d = 0, scale = 0;
      for (std::size_t i = 0; i < a.samples.size(); ++i) {
        d = std::max(d, (R * a.samples[i].sigma * R.transpose() - b.samples[i].sigma).cwiseAbs().maxCoeff());
        scale = std::max(scale, a.samples[i].sigma.cwiseAbs().maxCoeff());
      }
      EXPECT_LE(d, 1e-12 * scale) << "theta " << theta << " alpha " << alpha;
    }
  }
}

// Long after the turn the material forgets the old direction: sigma -> R(theta) sigma_ss R^T.
// The slowest relaxation rate of this law is 1/tau_p + 1/tau_f = 1.25, so 40 time units after
// the switch leave e^-50 of the transient: 1e-12 of the stress is round-off.
TEST(ShearHistoryPoint, StressTurnsWithTheShearDirection) {
  ShearProtocol r{"rotation", 1.5, 2.0, 42.0};
  r.rotation_angle = 135;
  const auto a = run(r);
  const Mat3 L0 = simple_shear(1.5);
  const Mat3 ss = law()->stress(law()->steady_state(L0, 0.6), L0);
  const Mat3 R = about_y(135);
  const Mat3 expected = R * ss * R.transpose();
  EXPECT_LE((a.samples.back().sigma - expected).cwiseAbs().maxCoeff(), 1e-12 * ss.cwiseAbs().maxCoeff());
  // And the shear stress along the new direction crossed zero on the way (turn > 90 degrees).
  EXPECT_GT(summarize(a.samples, r).strain_to_zero_crossing, 0.0);
  r.rotation_angle = 45;
  EXPECT_TRUE(std::isnan(summarize(run(r).samples, r).strain_to_zero_crossing));
}

TEST(ShearHistoryPoint, LoadingSectionReadsTheNewKeys) {
  ParameterValues v("Loading");
  for (const auto& e : loading_section().entries) v.set(e.name, e.default_value);
  v.set("Protocol", "rotation");
  v.set("Rotation angle", "90");
  const ShearProtocol p = shear_protocol(v);
  EXPECT_EQ(p.kind, "rotation");
  EXPECT_EQ(p.rotation_angle, 90.0);
  const auto path = make_shear_path(p);
  EXPECT_EQ(path->L(p.switch_time)(2, 1), p.shear_rate);
  EXPECT_EQ(path->L(p.switch_time)(0, 1), 0.0);
  EXPECT_EQ(path->L_before(p.switch_time)(0, 1), p.shear_rate);
  // A switch outside the run names the key.
  ShearProtocol bad = p;
  bad.switch_time = 5;
  try {
    make_shear_path(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Loading/Switch time"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grainflow::testing

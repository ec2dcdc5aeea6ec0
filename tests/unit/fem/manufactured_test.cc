// Manufactured solutions with measured convergence orders in space and time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <complex>

#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

using cd = std::complex<double>;

// Co-rotational Jeffreys (constant law, c1 = c3 = 0) held in the steady velocity field
// u0(y) = U (y + a sin(pi y)), H = 1, by a body force. At each point gamma_dot = g0(y) is
// constant in time and z = s_p,xy + i (s_p,xx - s_p,yy)/2 obeys dz/dt = (i g0 - 1/tau) z + G g0
// (the spin terms rotate the stress), so from rest z = G g0 (e^{lambda t} - 1)/lambda,
// lambda = i g0 - 1/tau, and sigma_xy = Re z + eta_s g0. The force is f = -d sigma_xy/dy
// (u_t = 0). The discrete solution has u != u0 only through discretisation errors, in space
// and in the stress update along the steps, and its wall stress must follow the exact one.
struct JeffreysMms {
  double U = 1, a = 0.3, G = 1, tau = 1, eta_s = 0.1;
  double g0(double y) const { return U * (1 + a * M_PI * std::cos(M_PI * y)); }
  double u0(double y) const { return U * (y + a * std::sin(M_PI * y)); }
  cd z(double g, double t) const {
    const cd l(-1 / tau, g);
    return G * g * (std::exp(l * t) - 1.0) / l;
  }
  double stress(double y, double t) const { return z(g0(y), t).real() + eta_s * g0(y); }
  double force(double y, double t) const {
    const double g = g0(y), dg = -U * a * M_PI * M_PI * std::sin(M_PI * y);
    const cd l(-1 / tau, g), e = std::exp(l * t), F = (e - 1.0) / l, dF = t * e / l - (e - 1.0) / (l * l);
    const double ds_dg = (G * F + G * g * cd(0, 1) * dF).real() + eta_s;
    return -ds_dg * dg;
  }
};

struct MmsError {
  double u = 0, wall = 0;
};

ManufacturedTerms mms_terms(const JeffreysMms& m) {
  ManufacturedTerms terms;
  terms.body_force = [m](double y, double t) { return m.force(y, t); };
  terms.initial_velocity = [m](double y) { return m.u0(y); };
  terms.lower_wall = [](double) { return 0.0; };
  terms.upper_wall = [m](double) { return m.u0(1.0); };
  return terms;
}

MmsError run_mms(int cells, int degree, double dt) {
  const JeffreysMms m;
  Overrides o = jeffreys_material(m.eta_s, m.G, m.tau);
  o["Boundary/End time"] = "1";
  o["Output/Profiles at"] = "1";
  o["Discretization/Cells"] = std::to_string(cells);
  o["Discretization/Degree"] = std::to_string(degree);
  o["Discretization/Time step"] = std::to_string(dt);
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model, mms_terms(m));
  MmsError e;
  const auto& p = r.profiles.back();
  for (std::size_t i = 0; i < p.x.size(); ++i) e.u = std::max(e.u, std::abs(p.u[i] - m.u0(p.x[i])));
  for (const auto& w : r.wall)
    if (w.t > 0)
      e.wall = std::max({e.wall, std::abs(w.s_upper - m.stress(1.0, w.t)), std::abs(w.s_lower - m.stress(0.0, w.t))});
  return e;
}

// Space: dt = 1e-3 (time error below the space error at these meshes), 4 -> 8 -> 16 cells.
// Velocity error at the quadrature points: Q1 1.6e-2 4.4e-3 1.1e-3 (orders 1.9, 2.0); Q2
// 1.1e-3 1.2e-4 1.5e-5 (orders 3.1, 3.0), measured.
TEST(ManufacturedSolution, JeffreysSpaceOrderIsDegreePlusOne) {
  for (int degree : {1, 2}) {
    const auto e4 = run_mms(4, degree, 1e-3), e8 = run_mms(8, degree, 1e-3), e16 = run_mms(16, degree, 1e-3);
    const double o1 = std::log2(e4.u / e8.u), o2 = std::log2(e8.u / e16.u);
    std::printf("MMS space, Q%d: |u err| %.2e %.2e %.2e, orders %.2f %.2f\n", degree, e4.u, e8.u, e16.u, o1, o2);
    EXPECT_GT(o2, degree + 1 - 0.25);
  }
}

// Time: 32 Q2 cells (space error ~1e-8), dt = 0.04 -> 0.02 -> 0.01; the wall stress error
// (the whole history) is second order (the BDF2 momentum step and the SDIRK2 stress update):
// measured 1.5e-4 3.7e-5 9.2e-6, orders 2.00 2.00; the final velocity error orders 1.95 1.8.
TEST(ManufacturedSolution, JeffreysTimeOrderIsTwo) {
  const auto a = run_mms(32, 2, 0.04), b = run_mms(32, 2, 0.02), c = run_mms(32, 2, 0.01);
  const double o1 = std::log2(a.wall / b.wall), o2 = std::log2(b.wall / c.wall);
  std::printf("MMS time: |wall stress err| %.2e %.2e %.2e, orders %.2f %.2f; |u err| %.2e %.2e %.2e\n", a.wall,
              b.wall, c.wall, o1, o2, a.u, b.u, c.u);
  EXPECT_GT(o2, 1.8);
  EXPECT_GT(std::log2(b.u / c.u), 1.7);
}

// Error control on the manufactured solution (Discretization/Tolerance; the estimate is the
// companion run's, fem/couette.cc): Q3 on 16 cells (32 cells give the same errors within 1 %
// to 1e-4; at 1e-5 1.05 against 1.30 x tol, a fifth of that row is space error), the wall stresses at t = 0.1 ... 1 every 0.05
// against the exact ones, relative to the largest exact wall stress (the tolerance's unit).
// The achieved error within 3 of the tolerance and not 30 below it, and the estimate within 3
// of the error either way, on a problem whose stress is never steady. Measured: error 0.11,
// 0.32, 0.72, 1.30 x tol, estimate 0.84, 1.75, 1.28, 1.11 x the error. Before the companion's
// largest step followed the output interval (fem/couette.cc) it was 7.6 x at 1e-3 (U = 1, the
// companion then at 4 x Tolerance).
TEST(ManufacturedSolution, ControlledStepsMeetTheToleranceAndTheEstimateBoundsTheError) {
  JeffreysMms m;
  m.U = 2;  // the stress turns twice as fast: from 1e-2 on the tolerance, not the output times, sets the steps
  double unit = 0;
  for (int k = 1; k <= 20; ++k)
    unit = std::max({unit, std::abs(m.stress(0.0, 0.05 * k)), std::abs(m.stress(1.0, 0.05 * k))});
  for (const double tol : {1e-2, 1e-3, 1e-4, 1e-5}) {
    Overrides o = jeffreys_material(m.eta_s, m.G, m.tau);
    o["Boundary/End time"] = "1";
    o["Output/Interval"] = "0.05";
    o["Discretization/Cells"] = "16";
    o["Discretization/Degree"] = "3";
    o["Discretization/Time step"] = "0.5";  // the largest step: the tolerance, not it, sets the steps
    char t[16];
    std::snprintf(t, sizeof t, "%.0e", tol);
    o["Discretization/Tolerance"] = t;
    const Achieved a = achieved(o, 0.1, [&](bool upper, double time) { return m.stress(upper ? 1.0 : 0.0, time); },
                                mms_terms(m));
    const double error = a.error / unit, estimate = a.estimate / unit;
    std::printf("MMS, Tolerance %.0e: error %.2e (%.2f x tol), estimate %.2f x error, %ld steps\n", tol, error,
                error / tol, estimate / error, a.steps);
    EXPECT_EQ(a.samples, 19) << tol;
    EXPECT_LE(error, 3 * tol) << tol;
    EXPECT_GE(error, tol / 30) << tol;  // the steps follow the tolerance
    EXPECT_LE(estimate, 3 * error) << tol;
    EXPECT_GE(estimate, error / 3) << tol;
  }
}

}  // namespace
}  // namespace grainflow::fem::testing

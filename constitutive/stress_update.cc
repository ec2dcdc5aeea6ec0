#include "constitutive/stress_update.h"

#include "constitutive/integrators/sdirk2.h"

namespace grainflow::constitutive {

namespace {
Mat3 unit_L(int k) {
  Mat3 E = Mat3::Zero();
  E(k / 3, k % 3) = 1.0;
  return E;
}
}  // namespace

StressUpdateResult update_stress(const Model& model, const State& y_n, const Mat3& L_n, const Mat3& L_np1,
                                 double dt, bool want_tangent) {
  IntegratorStats stats;
  auto path_for = [&](const Mat3& L1) {
    return [&, L1](double t, Mat3& L, Mat3& Ldot) {
      const double s = t / dt;
      L = L_n + s * (L1 - L_n);
      Ldot = (L1 - L_n) / dt;
    };
  };
  sdirk2::StageData s1, s2;
  StressUpdateResult r;
  r.y = sdirk2::step(model, y_n, 0.0, dt, path_for(L_np1), stats, &s1, &s2);
  r.sigma = model.stress(r.y, L_np1);
  r.tangent.setZero();
  if (!want_tangent) return r;

  // Implicit differentiation of the two stage equations with respect to p = L_np1:
  //   (I - g h J1) dY1 = g h df1/dp,   k1 = (Y1 - y)/(g h)
  //   (I - g h J2) dY2 = (1 - g) h (J1 dY1 + df1/dp) + g h df2/dp.
  // The explicit p-derivatives of the rate and of the stress are central differences.
  const double g = sdirk2::gamma, gh = g * dt;
  const int n = model.state_size();
  State fp(n), fm(n);
  for (int k = 0; k < 9; ++k) {
    const double eps = 1e-6 * std::max(1.0, L_np1.cwiseAbs().maxCoeff());
    const Mat3 E = unit_L(k) * eps;
    auto rate_at = [&](const State& Y, double t, const Mat3& L1, State& out) {
      Mat3 L, Ldot;
      path_for(L1)(t, L, Ldot);
      model.rate(Y, L, Ldot, out);
    };
    rate_at(s1.Y, gh, L_np1 + E, fp);
    rate_at(s1.Y, gh, L_np1 - E, fm);
    const State df1 = (fp - fm) / (2 * eps);
    rate_at(s2.Y, dt, L_np1 + E, fp);
    rate_at(s2.Y, dt, L_np1 - E, fm);
    const State df2 = (fp - fm) / (2 * eps);
    const State dY1 = s1.lu.solve(gh * df1);
    const State dk1 = s1.J * dY1 + df1;
    const State dY2 = s2.lu.solve((1.0 - g) * dt * dk1 + gh * df2);
    // d sigma = d stress/dy . dY2 + d stress/dL (both by differences of the linear map y -> stress).
    const Vec6 dsig_dL =
        (to_voigt(model.stress(r.y, L_np1 + E)) - to_voigt(model.stress(r.y, L_np1 - E))) / (2 * eps);
    const double ey = 1e-6 * std::max(1.0, r.y.norm());
    const State yp = r.y + ey * dY2 / std::max(dY2.norm(), 1e-300);
    const double scale = dY2.norm() / ey;
    const Vec6 dsig_dy = dY2.norm() > 0 ? Vec6((to_voigt(model.stress(yp, L_np1)) - to_voigt(r.sigma)) * scale)
                                        : Vec6::Zero();
    r.tangent.col(k) = dsig_dL + dsig_dy;
  }
  return r;
}

}  // namespace grainflow::constitutive

// `implicit`: SDIRK2 (second order, L-stable) with Newton, for velocity gradients that vary
// within a step or models that are not affine. Steps of at most `Time step`, the last one of
// an interval shortened so that output and switch times are hit exactly. Its consistent
// tangent differentiates the stage equations (exact for the discrete step, not a difference
// of whole steps).
#include <cmath>

#include "constitutive/integrators/integrator.h"
#include "constitutive/integrators/sdirk2.h"

namespace grainflow::constitutive {
namespace {

class ImplicitIntegrator final : public Integrator {
 public:
  explicit ImplicitIntegrator(const ParameterValues& v) : dt_(v.real("Time step")) {}
  std::string name() const override { return "implicit"; }

 protected:
  void step(const Model& model, State& y, double t0, double t1, const LoadingPath& path, Tangent* tangent) override {
    const double h = t1 - t0;
    if (h <= 0) return;
    const int steps = std::max(1, int(std::ceil(h / dt_ - 1e-9)));
    const double k = h / steps;
    const double mid = 0.5 * (t0 + t1);
    const bool constant = path.constant_on(t0, t1);
    const Mat3 Lc = path.L(mid);
    auto at = [&](double t, Mat3& L, Mat3& Ldot) {
      if (constant) {
        L = Lc;
        Ldot.setZero();
      } else {
        // Right limits are taken inside the open interval, never at a jump.
        const double tt = std::min(std::max(t, t0 + 1e-12 * h), t1 - 1e-12 * h);
        L = path.L(t == t1 ? t : tt);
        if (t == t1) L = path.L_before(t1);
        Ldot = path.Ldot(tt);
      }
    };
    if (tangent) sensitivity_.start(model, path, t0, t1, *tangent);
    for (int s = 0; s < steps; ++s) {
      const double t = t0 + s * k, hs = s + 1 == steps ? t1 - t : k;
      sdirk2::step(model, y, t, hs, at, stats_, scratch_, tangent != nullptr);
      if (tangent) sensitivity_.propagate(model, t, hs, scratch_.s1, scratch_.s2);
    }
    if (tangent) sensitivity_.finish(model, y, *tangent);
  }

 private:
  // dy/dp along the step for p = the wanted components of L(t1), L linear on [t0, t1]:
  // differentiating the stage equations of each SDIRK2 step from y with dy/dp = S,
  //   (I - g h J1) dY1 = S + g h df1/dp,            dk1 = J1 dY1 + df1/dp,
  //   (I - g h J2) dY2 = S + (1 - g) h dk1 + g h df2/dp,   S <- dY2,
  // with the stage Jacobians at the converged stages. The explicit p-derivatives of the
  // rate (through L and Ldot) are central differences.
  struct Sensitivity {
    Mat3 L0, L1;
    double t0 = 0, H = 1;
    std::vector<int> cols;
    std::vector<State> S;
    void start(const Model& model, const LoadingPath& path, double a, double b, const Tangent& tangent) {
      L0 = path.L(a);
      L1 = path.L_before(b);
      t0 = a;
      H = b - a;
      cols.clear();
      for (int c = 0; c < 9; ++c)
        if (tangent.wants(c)) cols.push_back(c);
      S.resize(cols.size());
      for (auto& v : S) v.setZero(model.state_size());
    }
    Mat3 unit(int c) const {
      Mat3 E = Mat3::Zero();
      E(c / 3, c % 3) = 1.0;
      return E;
    }
    double eps() const { return 1e-6 * std::max(1.0, L1.cwiseAbs().maxCoeff()); }
    // d f / d p_c at stage value Y and time t into out, by central differences of the linear path.
    void df(const Model& model, const State& Y, double t, int c, State& out) {
      const double e = eps(), s = (t - t0) / H;
      const Mat3 E = unit(c) * e;
      const Mat3 dL = L1 - L0;
      model.rate(Y, L0 + s * (dL + E), (dL + E) / H, fp);
      model.rate(Y, L0 + s * (dL - E), (dL - E) / H, fm);
      out = (fp - fm) / (2 * e);
    }
    void propagate(const Model& model, double t, double h, const sdirk2::StageData& s1, const sdirk2::StageData& s2) {
      const double g = sdirk2::gamma, gh = g * h;
      for (std::size_t i = 0; i < cols.size(); ++i) {
        df(model, s1.Y, t + gh, cols[i], df1);
        df(model, s2.Y, t + h, cols[i], df2);
        rhs = S[i] + gh * df1;
        s1.solve(rhs, dY1);
        dk1.noalias() = s1.J * dY1;
        dk1 += df1;
        rhs = S[i] + (1.0 - g) * h * dk1 + gh * df2;
        s2.solve(rhs, S[i]);
      }
    }
    // Scratch reused from step to step (no allocation per stress update).
    State fp, fm, df1, df2, dY1, dk1, rhs;
    // d sigma = d stress/dy . S + d stress/dL (both by differences of stress()).
    void finish(const Model& model, const State& y, Tangent& tangent) const {
      const Vec6 sigma = to_voigt(model.stress(y, L1));
      for (std::size_t i = 0; i < cols.size(); ++i) {
        const double e = eps();
        const Mat3 E = unit(cols[i]) * e;
        const Vec6 dsig_dL = (to_voigt(model.stress(y, L1 + E)) - to_voigt(model.stress(y, L1 - E))) / (2 * e);
        const double n = S[i].norm();
        Vec6 dsig_dy = Vec6::Zero();
        if (n > 0) {
          const double ey = 1e-6 * std::max(1.0, y.norm());
          dsig_dy = (to_voigt(model.stress(y + (ey / n) * S[i], L1)) - sigma) * (n / ey);
        }
        tangent.dsigma_dL.col(cols[i]) = dsig_dL + dsig_dy;
      }
    }
  };
  double dt_;
  sdirk2::StepScratch scratch_;
  Sensitivity sensitivity_;
};

}  // namespace

GRAINFLOW_REGISTER(Integrator, "implicit", "SDIRK2: second-order, L-stable, Newton on each stage", {},
                   [](const ParameterValues& v) { return std::unique_ptr<Integrator>(new ImplicitIntegrator(v)); })

}  // namespace grainflow::constitutive

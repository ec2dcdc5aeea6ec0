#include "constitutive/integrators/sdirk2.h"

#include <sstream>

namespace grainflow::constitutive::sdirk2 {

void solve_stage(const Model& model, const State& base, double gh, const Mat3& L, const Mat3& Ldot,
                 const State& guess, StageData& out, IntegratorStats& stats, const char* where,
                 bool jacobian_at_solution) {
  const int n = model.state_size();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  if (model.affine_rate(base[Model::kPhi], L, Ldot, A, b)) {
    // Affine rate: (I - gh A) Y = base + gh b, no iteration.
    out.J = A;
    out.lu.compute(I - gh * A);
    out.Y = out.lu.solve(base + gh * b);
    ++stats.factorizations;
    return;
  }
  out.Y = guess;
  State f(n);
  for (int refresh = 0; refresh < 3; ++refresh) {
    model.rate_jacobian(out.Y, L, Ldot, out.J);
    ++stats.jacobian_evaluations;
    out.lu.compute(I - gh * out.J);
    ++stats.factorizations;
    for (int it = 0; it < 12; ++it) {
      model.rate(out.Y, L, Ldot, f);
      ++stats.rate_evaluations;
      const State r = out.Y - base - gh * f;
      const State dY = out.lu.solve(-r);
      out.Y += dY;
      if (!dY.allFinite()) break;
      if (dY.norm() <= 1e-12 * (1.0 + out.Y.norm())) {
        // The consistent tangent needs J and its LU at the converged stage value; the
        // simplified Newton iteration above kept those of the first iterate.
        if (jacobian_at_solution) {
          model.rate_jacobian(out.Y, L, Ldot, out.J);
          ++stats.jacobian_evaluations;
          out.lu.compute(I - gh * out.J);
          ++stats.factorizations;
        }
        return;
      }
    }
  }
  std::ostringstream msg;
  msg << "Newton iteration of the implicit stage did not converge " << where;
  throw NumericalError(msg.str());
}

State step(const Model& model, const State& y, double t, double h, const PathAt& path, IntegratorStats& stats,
           StageData* s1_out, StageData* s2_out) {
  const bool want_stages = s1_out != nullptr || s2_out != nullptr;
  StageData local1, local2;
  StageData& s1 = s1_out ? *s1_out : local1;
  StageData& s2 = s2_out ? *s2_out : local2;
  const double gh = gamma * h;
  Mat3 L, Ldot;
  path(t + gh, L, Ldot);
  solve_stage(model, y, gh, L, Ldot, y, s1, stats, "(stage 1)", want_stages);
  const State k1 = (s1.Y - y) / gh;  // stiffly accurate: no extra rate evaluation
  const State base2 = y + (1.0 - gamma) * h * k1;
  path(t + h, L, Ldot);
  solve_stage(model, base2, gh, L, Ldot, s1.Y, s2, stats, "(stage 2)", want_stages);
  ++stats.steps;
  return s2.Y;
}

}  // namespace grainflow::constitutive::sdirk2

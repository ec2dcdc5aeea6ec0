#include "constitutive/integrators/sdirk2.h"

#include <sstream>

namespace grainflow::constitutive::sdirk2 {

void StageData::factor(double gh) {
  // A 7-entry state whose last entry is decoupled (the ZR stress and phi: row and column 6 of J
  // are zero off the diagonal) is the 6 x 6 stress block and a scalar. Partial pivoting on the
  // whole matrix would never pick row 6 for columns 0-5 and eliminates nothing with it, so the
  // split is the same factorization (equal to round-off: Eigen's 7 x 7 kernels order some sums
  // differently) for less work.
  fixed7_ = J.rows() == 7;
  if (fixed7_) {
    split6_ = (J.row(6).head<6>().array() == 0).all() && (J.col(6).head<6>().array() == 0).all();
    if (split6_) {
      Mat6 M = -gh * J.topLeftCorner<6, 6>();
      M.diagonal().array() += 1.0;
      lu6_.compute(M);
      last_ = 1.0 - gh * J(6, 6);
      return;
    }
    Mat7 M = -gh * J;
    M.diagonal().array() += 1.0;
    lu7_.compute(M);
    return;
  }
  M_ = -gh * J;
  M_.diagonal().array() += 1.0;
  lu_.compute(M_);
}

void StageData::solve(const State& rhs, State& out) const {
  if (fixed7_ && split6_) {
    out.resize(7);
    out.head<6>() = lu6_.solve(rhs.head<6>());
    out[6] = rhs[6] / last_;
  } else if (fixed7_) {
    out = lu7_.solve(rhs);
  } else {
    out = lu_.solve(rhs);
  }
}

void solve_stage(const Model& model, const State& base, double gh, const Mat3& L, const Mat3& Ldot,
                 const State& guess, StageData& out, IntegratorStats& stats, const char* where,
                 bool jacobian_at_solution) {
  auto factor = [&] {
    out.factor(gh);
    ++stats.factorizations;
  };
  if (model.affine_rate(base[Model::kPhi], L, Ldot, out.J, out.b)) {
    // Affine rate: (I - gh A) Y = base + gh b, no iteration.
    factor();
    out.r = base + gh * out.b;
    out.solve(out.r, out.Y);
    return;
  }
  out.Y = guess;
  for (int refresh = 0; refresh < 3; ++refresh) {
    model.rate_jacobian(out.Y, L, Ldot, out.J);
    ++stats.jacobian_evaluations;
    factor();
    for (int it = 0; it < 12; ++it) {
      model.rate(out.Y, L, Ldot, out.f);
      ++stats.rate_evaluations;
      out.r = -(out.Y - base - gh * out.f);  // minus the residual
      out.solve(out.r, out.dY);
      out.Y += out.dY;
      if (!out.dY.allFinite()) break;
      if (out.dY.norm() <= 1e-12 * (1.0 + out.Y.norm())) {
        // The consistent tangent needs J and its LU at the converged stage value; the
        // simplified Newton iteration above kept those of the first iterate.
        if (jacobian_at_solution) {
          model.rate_jacobian(out.Y, L, Ldot, out.J);
          ++stats.jacobian_evaluations;
          factor();
        }
        return;
      }
    }
  }
  std::ostringstream msg;
  msg << "Newton iteration of the implicit stage did not converge " << where;
  throw NumericalError(msg.str());
}

void step(const Model& model, State& y, double t, double h, const PathAt& path, IntegratorStats& stats,
          StepScratch& scratch, bool with_jacobians) {
  StageData& s1 = scratch.s1;
  StageData& s2 = scratch.s2;
  const double gh = gamma * h;
  Mat3 L, Ldot;
  path(t + gh, L, Ldot);
  solve_stage(model, y, gh, L, Ldot, y, s1, stats, "(stage 1)", with_jacobians);
  scratch.k1 = (s1.Y - y) / gh;  // stiffly accurate: no extra rate evaluation
  scratch.base2 = y + (1.0 - gamma) * h * scratch.k1;
  path(t + h, L, Ldot);
  solve_stage(model, scratch.base2, gh, L, Ldot, s1.Y, s2, stats, "(stage 2)", with_jacobians);
  ++stats.steps;
  y = s2.Y;
}

}  // namespace grainflow::constitutive::sdirk2

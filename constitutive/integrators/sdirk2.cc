#include "constitutive/integrators/sdirk2.h"

#include <sstream>

namespace grainflow::constitutive::sdirk2 {

void StageData::factor(double gh) {
  // The ZR state (7 entries: the stress in Voigt order xx, yy, zz, xy, xz, yz, then phi) falls
  // apart into blocks that J does not couple (zero entries off the blocks): phi is decoupled
  // from the stress, and in a shear in the x-y plane (the Couette flows) the in-plane stress
  // (xx, yy, zz, xy) from the out-of-plane pair (xz, yz). Partial pivoting on the whole matrix
  // would never pick a row of another block (it is zero in the column) and eliminates nothing
  // with it, so the blocks give the same factorization (equal to round-off: Eigen's kernels
  // of another size order some sums differently) for a third of the work.
  fixed7_ = J.rows() == 7;
  if (fixed7_) {
    auto zero = [&](int r0, int nr, int c0, int nc) { return (J.block(r0, c0, nr, nc).array() == 0).all(); };
    const bool phi_apart = zero(6, 1, 0, 6) && zero(0, 6, 6, 1);
    blocks_ = !phi_apart                              ? Blocks::whole
              : zero(0, 4, 4, 2) && zero(4, 2, 0, 4) ? Blocks::in_plane_out_of_plane_phi
                                                      : Blocks::stress_phi;
    last_ = 1.0 - gh * J(6, 6);
    if (blocks_ == Blocks::in_plane_out_of_plane_phi) {
      Mat4 A = -gh * J.topLeftCorner<4, 4>();
      A.diagonal().array() += 1.0;
      inv4_ = A.inverse();
      Mat2 B = -gh * J.block<2, 2>(4, 4);
      B.diagonal().array() += 1.0;
      inv2_ = B.inverse();
    } else if (blocks_ == Blocks::stress_phi) {
      Mat6 M = -gh * J.topLeftCorner<6, 6>();
      M.diagonal().array() += 1.0;
      lu6_.compute(M);
    } else {
      Mat7 M = -gh * J;
      M.diagonal().array() += 1.0;
      lu7_.compute(M);
    }
    return;
  }
  M_ = -gh * J;
  M_.diagonal().array() += 1.0;
  lu_.compute(M_);
}

void StageData::solve(const State& rhs, State& out) const {
  if (!fixed7_) {
    out = lu_.solve(rhs);
    return;
  }
  out.resize(7);
  switch (blocks_) {
    case Blocks::in_plane_out_of_plane_phi:
      out.head<4>() = inv4_ * rhs.head<4>();
      out.segment<2>(4) = inv2_ * rhs.segment<2>(4);
      out[6] = rhs[6] / last_;
      break;
    case Blocks::stress_phi:
      out.head<6>() = lu6_.solve(rhs.head<6>());
      out[6] = rhs[6] / last_;
      break;
    case Blocks::whole:
      out = lu7_.solve(rhs);
      break;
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

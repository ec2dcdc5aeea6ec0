// Alexander's two-stage SDIRK scheme (gamma = 1 - 1/sqrt 2): second order, L-stable and
// stiffly accurate, so tau -> 0 gives the viscous limit instead of the oscillation a
// trapezoidal rule would leave. Used by the `implicit` integrator (steps and consistent tangent).
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive::sdirk2 {

inline const double gamma = 1.0 - 1.0 / std::sqrt(2.0);

/// Velocity gradient and its rate at a time inside the step.
using PathAt = std::function<void(double t, Mat3& L, Mat3& Ldot)>;

struct StageData {
  State Y;                // stage value
  Eigen::MatrixXd J;      // d f / d y at the stage
  /// Factorizes I - gh J (J: this stage's Jacobian) for solve().
  void factor(double gh);
  /// out = (I - gh J)^-1 rhs.
  void solve(const State& rhs, State& out) const;
  // Scratch of the stage solve, kept with the stage so that a caller reusing its StageData
  // (one per integrator) allocates nothing per step: at a Couette quadrature point the heap
  // traffic of fresh temporaries was a fifth of the stress update.
  Eigen::VectorXd b, f, r, dY;

 private:
  // The ZR state (7 entries) is factorized at fixed size (unrolled, on the stack: the
  // dynamic-size LU of a 7 x 7 matrix was a tenth of a Couette run); other sizes dynamically.
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  using Mat2 = Eigen::Matrix<double, 2, 2>;
  bool fixed7_ = false;
  // The blocks of a 7-entry J that factor() found uncoupled: stress 0-3 | 4-5 | phi, stress | phi, none.
  enum class Blocks { in_plane_out_of_plane_phi, stress_phi, whole } blocks_ = Blocks::whole;
  Eigen::PartialPivLU<Mat7> lu7_;
  Eigen::PartialPivLU<Mat6> lu6_;
  // The in-plane and out-of-plane blocks by their inverses: Eigen's closed forms of 4 x 4 and
  // 2 x 2 cost a fraction of a pivoted LU and its solve (the LU of the 4 x 4 block was an eighth
  // of a dense-law Couette run). I - gh J is an identity plus a small relaxation-rotation there,
  // far from singular; a singular one gives non-finite entries, which the callers test.
  Mat4 inv4_;
  Mat2 inv2_;
  double last_ = 1;  // 1 - gh J(6, 6) (phi apart)
  Eigen::MatrixXd M_;  // I - gh J
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// The step's other scratch (stage 1 slope, stage 2 base), reused like StageData's.
struct StepScratch {
  StageData s1, s2;
  State k1, base2;
};

/// Solves Y = base + gamma h f(Y, L, Ldot) by Newton (direct solve when the rate is affine).
/// Throws NumericalError naming `where` if Newton does not converge. With
/// jacobian_at_solution, out.J and its factorization belong to the converged Y (for tangents).
void solve_stage(const Model& model, const State& base, double gh, const Mat3& L, const Mat3& Ldot,
                 const State& guess, StageData& out, IntegratorStats& stats, const char* where,
                 bool jacobian_at_solution = false);

/// One step from t to t + h: y becomes the new state; with_jacobians, the two stages of
/// `scratch` carry their Jacobians at the converged stage values (for tangents).
void step(const Model& model, State& y, double t, double h, const PathAt& path, IntegratorStats& stats,
          StepScratch& scratch, bool with_jacobians = false);

}  // namespace grainflow::constitutive::sdirk2

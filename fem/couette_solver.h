// The Couette solver common to both geometries (step-22/step-44 layout): setup_system,
// assemble_system, solve, output_results, run. The geometry enters only through the weight
// of the 1D integral and the shear rate gamma_dot = du/dx - k(x) u (planar: weight 1, k = 0;
// cylindrical: weight r, k = 1/r), so both are the same code.
//
// Weak form (test function w vanishing on the walls), cylindrical written out:
//   integral rho u_t w r dr + integral s(gamma_dot(u)) gamma_dot(w) r dr = [r s w]_{R_i}^{R_o}
// with gamma_dot(w) = w' - w/r: this is rho u_t = r^-2 (r^2 s)' multiplied by w r and
// integrated by parts (the virtual power). The tangent is symmetric, w = u gives the energy
// balance and w = r (in the space for every degree) gives d/dt integral rho u r^2 dr =
// [r^2 s]: angular momentum is balanced exactly by the wall torques, which are the residuals
// of the wall rows (reaction forces), as is the planar wall stress.
#pragma once

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <memory>

#include "constitutive/integrators/integrator.h"
#include "fem/common/banded_lu.h"
#include "fem/common/mesh_steps.h"
#include "fem/common/quadrature_history.h"
#include "fem/common/step_control.h"
#include "fem/common/time_stepping.h"
#include "fem/common/transient_refinement.h"
#include "fem/couette.h"

namespace grainflow::fem {

class CouetteOutput;

/// Whether a Cells = 0 scene keeps the wall layer of its mesh: Wall layer = always, or
/// automatic and the law needs it at the nominal shear rate (fem::needs_wall_layer).
bool uses_wall_layer(const CouetteSettings& s, const constitutive::Model& model);

class CouetteSolver {
 public:
  CouetteSolver(const CouetteSettings& settings, const constitutive::Model& model, const ManufacturedTerms& mms);
  virtual ~CouetteSolver();
  CouetteResult run();
  /// Wall samples of the same scene at `ratio` times the tolerance: each sample of this run
  /// then carries the estimate of its error (error_estimate).
  void set_companion(std::vector<WallSample> samples, double ratio);

 protected:
  /// Mesh over [lower, upper] before adaptive refinement.
  virtual void make_grid(dealii::Triangulation<1>& tria) const = 0;
  /// Weight of the 1D integrals: 1 (planar) or r.
  virtual double weight(double x) const = 0;
  /// k(x) in gamma_dot = du/dx - k u: 0 (planar) or 1/r.
  virtual double curvature(double x) const = 0;
  /// Steady velocity and shear rate at wall speed U (initial state `steady`, adaptive refinement).
  virtual double steady_velocity(double x) const = 0;
  virtual double steady_shear_rate(double x) const = 0;
  bool lower_moves() const { return settings_.geometry.type == CouetteGeometry::cylindrical; }

  const CouetteSettings settings_;
  const constitutive::Model& model_;
  const ManufacturedTerms mms_;

 private:
  void setup_mesh();
  void setup_system();
  /// Transient refinement: refines around the zeros of gamma_dot at t_n and coarsens behind
  /// them (fem/common/transient_refinement.h), moving u_n, u_{n-1} and the quadrature-point
  /// state onto the new mesh; false if the mesh stays as it is.
  bool adapt_mesh();
  /// Wall stresses (lower, upper) at t_n from the state there: the reactions of the wall rows
  /// with the stress at t_n and the backward difference of the velocity (what a change of the
  /// mesh changes in the controlled quantities).
  std::pair<double, double> step_end_reactions() const;
  void set_initial_state();
  /// Wall speeds (lower, upper) just after t, or just before t when `left`.
  std::pair<double, double> wall_speeds(double t, bool left) const;
  void apply_jump(double t);
  /// Newton on one coupled step from t over h; false if it did not converge.
  bool step(double t, double h, bool bdf2);
  // Newton's stopping residual under error control (a stress times the weight, CouetteSolver::step).
  double newton_tolerance() const;
  /// Residual and trial stresses (with their tangent if asked) at u_ for the step (h, bdf,
  /// history term); returns its norm.
  double assemble_residual(double t1, double h, const BdfCoefficients& bdf, double& scale, bool want_tangent);
  /// Newton matrix with the tangent in dsdg_ (from this or an earlier assemble_residual).
  void assemble_matrix(const BdfCoefficients& bdf);
  /// The integration step at point p to shear rate g over h; with dsdg, d sigma_xy / d gamma_dot
  /// from the consistent tangent. Throws NumericalError naming the point where it fails.
  void update_point(std::size_t p, double g, double h, constitutive::State& y, constitutive::Mat3& sigma,
                    double* dsdg = nullptr);
  /// d sigma_xy / d gamma_dot at point p by a difference of the stress update (the baseline).
  double difference_tangent(std::size_t p, double h);
  void solve();
  /// Solves the step from t of h, quartered on a Newton failure (not accepted); returns the
  /// step solved.
  double solve_step(double t, double h);
  /// solve_step, accepted.
  double fixed_step(double t, double h);
  /// Error-controlled step from t of at most h (fem/common/step_control.h): retried smaller
  /// while its estimated error exceeds the tolerance; returns the step taken and the next one
  /// to try in next_h.
  double controlled_step(double t, double h, StepController& controller, double& next_h);
  /// Wall stresses (lower, upper) of the last residual: the reactions of the wall rows.
  std::pair<double, double> wall_stresses() const;
  void accept(double t, double h);
  void initial_reactions();
  WallSample wall_sample(double t);
  /// Estimated error of the wall stresses of w from the companion run (0 without one).
  double estimated_error(const WallSample& w) const;
  Profile profile(double t) const;

  dealii::Triangulation<1> triangulation_;
  dealii::FE_Q<1> fe_;
  dealii::DoFHandler<1> dof_handler_;
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> system_matrix_;
  BandedLU direct_;  // the Newton matrix's factorization
  int lower_bandwidth_ = 0, upper_bandwidth_ = 0;  // of sparsity_
  dealii::Vector<double> u_, u_n_, u_nm1_, u_nm2_, history_, residual_, du_;
  unsigned int lower_dof_ = 0, upper_dof_ = 0;
  QuadratureHistory qp_;
  std::unique_ptr<constitutive::Integrator> integrator_;
  std::vector<double> dsdg_;  // d sigma_xy / d gamma_dot at the trial state (the Newton matrix)
  bool tangent_in_hand_ = false;  // dsdg_ is from this mesh and wall motion (step())
  double h_prev_ = 0, h_prev2_ = 0;  // the last two steps (h_prev2_: the one before)
  StepHistory estimate_history_;      // controlled steps: wall stresses and sigma_xy at past ends
  std::vector<double> controlled_, local_error_;
  double stress_scale_ = 1;           // steady |sigma_xy| at the nominal shear rate (tolerance unit)
  // The first step after a jump of the wall speed (Time step / 2^Switch substeps; with Cells = 0
  // also within the diffusion time of the moving-wall cell).
  double first_step_after_jump() const;
  // Refuses a law whose instantaneous viscosity is negative (InputError naming the key).
  void check_well_posed() const;
  double h_jump_ = 0;  // first_step_after_jump() of this run
  std::vector<WallSample> companion_;  // the run at companion_ratio_ times the tolerance
  double companion_ratio_ = 1;
  std::vector<double> jumps_;  // times of the jumps of the wall speed
  double t_jump_ = 0;                 // the last jump of the wall speed (or the start)
  KinkRefinementRule kink_rule_;  // transient refinement
  std::vector<std::vector<ShearRateZero>> recent_zeros_;  // of the last steps, newest last
  double gamma_scale_ = 1e-300;  // typical shear rate (difference step of the tangent)
  bool have_history_ = false;
  bool have_history2_ = false;  // u_nm2_ and h_prev2_ belong to this mesh and this stretch between jumps
  double wall_work_ = 0, stress_work_ = 0, impulse_ = 0;
  WallSample last_;
  double last_wall_power_ = 0, last_stress_power_ = 0, last_force_ = 0;
  std::string failure_;
  CouetteStats stats_;
  std::unique_ptr<CouetteOutput> output_;
  friend class CouetteOutput;
};

/// The solver for the scene's geometry.
std::unique_ptr<CouetteSolver> make_couette_solver(const CouetteSettings& settings, const constitutive::Model& model,
                                                   const ManufacturedTerms& mms = {});


}  // namespace grainflow::fem

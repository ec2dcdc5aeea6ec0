// Continuum Couette flows (issue #5): the momentum balance with a constitutive model in a
// planar or cylindrical Couette cell, one-dimensional across the gap. This header has no
// deal.II in it; the solver classes are in couette_planar.h and couette_cylindrical.h.
//
// Planar: plates at y = 0 (fixed) and y = H (moving at U(t) in x), rho du/dt = d sigma_xy/dy.
// Cylindrical: inner cylinder R_i turning with surface speed U(t), outer R_o fixed,
// u = u_theta(r). In the co-moving polar basis each point is in simple shear at rate
// gamma_dot = r d(u/r)/dr, with the local axes x = e_theta, y = e_r (so sigma_xy = sigma_rtheta,
// sigma_yy = sigma_rr, sigma_xx = sigma_thetatheta; no sign change, gamma_dot < 0 when the
// inner cylinder turns forward), and rho du/dt = r^-2 d(r^2 sigma_rtheta)/dr.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "constitutive/model.h"
#include "fem/common/couette_settings.h"

namespace grainflow::fem {

/// Programmatic extras for verification (manufactured solutions); not in scene files.
struct ManufacturedTerms {
  std::function<double(double x, double t)> body_force;  // f added to the momentum balance: rho u_t = div s + f
  std::function<double(double x)> initial_velocity;      // replaces rest/steady (stress at rest)
  std::function<double(double t)> lower_wall, upper_wall;  // wall speeds replacing the protocol
};

/// One time: quantities at the walls and the global balances. "lower" is y = 0 or r = R_i.
struct WallSample {
  double t = 0;
  double wall_speed = 0;
  double s_lower = 0, s_upper = 0;  // sigma_xy (planar) or sigma_rtheta (cylindrical) at the walls
  double torque_lower = 0, torque_upper = 0;  // cylindrical: torque per unit length each wall applies to the material
  double momentum = 0;       // planar: integral rho u dy; cylindrical: integral rho u r^2 dr (angular / 2 pi)
  double kinetic_energy = 0; // integral rho u^2 / 2 (r dr for cylindrical, per radian)
  double wall_work = 0;      // time integral of the wall power (trapezoid)
  double stress_work = 0;    // time integral of integral sigma_xy gamma_dot (stored + dissipated)
  double wall_impulse = 0;   // time integral of the net wall force (planar) or torque / 2 pi (cylindrical)
  // Error-controlled runs (Discretization/Tolerance > 0): the step that ended here and the
  // estimated error of the wall stresses (largest of both walls, fem/common/step_control.h).
  double time_step = 0;
  double error_estimate = 0;
  // A row of wall.csv (t = 0, the Output/Interval times and the end; every step if Interval is
  // 0): what summary.json's largest estimate is taken over.
  bool row = false;
};

struct Profile {
  double t = 0;
  std::vector<double> x, u, gamma_dot, sxx, syy, szz, sxy;  // at quadrature points, sorted by x
};

struct CouetteStats {
  long steps = 0, newton_iterations = 0, stress_updates = 0, step_cuts = 0, rejected_steps = 0;
  int cells = 0, dofs = 0;  // of the last mesh
  bool wall_layer = false;  // Cells = 0: the moving-wall layer and resolved first steps used
  // Transient refinement: the mesh changes and the largest number of cells during the run.
  long remeshes = 0;
  int max_cells = 0;
  double run_seconds = 0;     // with the companion run of an error-controlled run
  double estimate_seconds = 0;  // the companion run (the error estimate's cost)
};

struct CouetteResult {
  std::vector<WallSample> wall;  // after every step (t = 0 first)
  std::vector<Profile> profiles;
  CouetteStats stats;
  /// The moving wall's shear stress (planar: upper, cylindrical: lower).
  static double moving(const WallSample& w, CouetteGeometry g) { return g == CouetteGeometry::planar ? w.s_upper : w.s_lower; }
};

/// Runs the scene; files go to settings.output.directory when it is not empty.
CouetteResult run_couette(const CouetteSettings& settings, const constitutive::Model& model,
                          const ManufacturedTerms& mms = {});

}  // namespace grainflow::fem

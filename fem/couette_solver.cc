#include "fem/couette_solver.h"

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_refinement.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/numerics/matrix_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <sstream>

#include "common/io.h"
#include "common/parameters.h"
#include "constitutive/stress_update.h"
#include "fem/common/gauss_transfer.h"
#include "fem/couette_output.h"

namespace grainflow::fem {

using constitutive::Mat3;
using constitutive::NumericalError;
using constitutive::simple_shear;

namespace {
// After a jump of the wall speed (or a cut step) steps grow by this factor up to Time step:
// the solution just after a jump varies on the time since the jump (a viscous layer growing
// like sqrt(t - t_jump)), so steps proportional to that time keep the error of the layer
// small; 2 is inside the BDF2 ratio limit 1 + sqrt(2).
constexpr double kStepGrowth = 2.0;
// Tolerance * this is the allowed local error per unit step: with it the achieved error of the
// wall stress is about the tolerance (measured, docs/flow.md "Error-controlled steps").
constexpr double kToleranceUnit = 3.0;
// Transient refinement: at most this many levels below the cells of the scene, and this many
// refine/coarsen passes per change of the mesh (a pass refines or coarsens by one level).
constexpr int kMaxLevel = 24, kMaxPasses = 40;
constexpr std::size_t kZeroMemory = 20;
// Newton keeps the tangent of an earlier step while each iteration reduces the residual at
// least this much (CouetteSolver::step).
constexpr double kSlowContraction = 0.1;
}  // namespace

bool uses_wall_layer(const CouetteSettings& s, const constitutive::Model& model) {
  const auto& d = s.discretization;
  if (d.wall_layer != WallLayer::automatic) return d.wall_layer == WallLayer::always;
  const double rate = std::abs(s.boundary.wall_speed) / (s.geometry.upper() - s.geometry.lower());
  return needs_wall_layer(model, s.material.volume_fraction, std::max(rate, 1e-10));
}

namespace {
// Cells = 0: the wall layer of the mesh from the tolerance stays only where the law needs it
// (fem::needs_wall_layer, docs/flow.md "The wall layer: which laws need it"); without it the
// mesh is the bulk alone (the layer replaced the bulk's wall cell) and the first step after a
// jump that of Time step / 2^Switch substeps.
CouetteSettings with_wall_layer_decided(CouetteSettings s, const constitutive::Model& model) {
  auto& d = s.discretization;
  if (!d.cells_from_tolerance) return s;
  d.wall_layer = uses_wall_layer(s, model) ? WallLayer::always : WallLayer::never;
  if (d.wall_layer == WallLayer::never) {
    d.cells -= d.wall_cells;
    d.wall_cells = 0;
  }
  return s;
}
}  // namespace

CouetteSolver::CouetteSolver(const CouetteSettings& settings, const constitutive::Model& model,
                             const ManufacturedTerms& mms)
    : settings_(with_wall_layer_decided(settings, model)), model_(model), mms_(mms),
      fe_(settings.discretization.degree), dof_handler_(triangulation_) {
  const auto& d = settings_.discretization;
  stats_.wall_layer = d.cells_from_tolerance && d.wall_layer == WallLayer::always;
}

CouetteSolver::~CouetteSolver() = default;

// Refinement where gamma_dot varies: cells are marked by h * (variation of the steady
// gamma_dot over the cell), which is the size of the interpolation error of u' there.
void CouetteSolver::setup_mesh() {
  make_grid(triangulation_);
  const auto& d = settings_.discretization;
  if (d.refinement != Refinement::adaptive) return;
  for (int cycle = 0; cycle < d.adaptive_cycles; ++cycle) {
    dealii::Vector<float> indicator(triangulation_.n_active_cells());
    for (const auto& cell : triangulation_.active_cell_iterators()) {
      const double a = cell->vertex(0)[0], b = cell->vertex(1)[0];
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k <= 8; ++k) {
        const double g = steady_shear_rate(a + (b - a) * k / 8.0);
        lo = std::min(lo, g);
        hi = std::max(hi, g);
      }
      indicator[cell->active_cell_index()] = float((b - a) * (hi - lo));
    }
    if (!(indicator.linfty_norm() > 0)) break;
    dealii::GridRefinement::refine_and_coarsen_fixed_number(triangulation_, indicator, 0.3, 0.0);
    triangulation_.execute_coarsening_and_refinement();
  }
}

void CouetteSolver::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  const unsigned int n = dof_handler_.n_dofs();
  if (settings_.discretization.transient_refinement) {
    // Refined cells come after the coarse ones in deal.II's numbering: dofs numbered by their
    // position keep the band of the Newton matrix at the degree.
    std::vector<dealii::Point<1>> support(n);
    dealii::DoFTools::map_dofs_to_support_points(dealii::MappingQ1<1>(), dof_handler_, support);
    std::vector<dealii::types::global_dof_index> order(n), renumbered(n);
    for (unsigned int i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return support[a][0] < support[b][0]; });
    for (unsigned int i = 0; i < n; ++i) renumbered[order[i]] = i;
    dof_handler_.renumber_dofs(renumbered);
  }
  dealii::DynamicSparsityPattern dsp(n);
  dealii::DoFTools::make_sparsity_pattern(dof_handler_, dsp);
  sparsity_.copy_from(dsp);
  system_matrix_.reinit(sparsity_);
  // The band the Newton matrix can fill: fixed by the mesh and the element, found once.
  lower_bandwidth_ = upper_bandwidth_ = 0;
  for (auto e = sparsity_.begin(); e != sparsity_.end(); ++e) {
    lower_bandwidth_ = std::max(lower_bandwidth_, int(e->row()) - int(e->column()));
    upper_bandwidth_ = std::max(upper_bandwidth_, int(e->column()) - int(e->row()));
  }
  for (auto* v : {&u_, &u_n_, &u_nm1_, &u_nm2_, &history_, &residual_, &du_}) v->reinit(n);

  const dealii::QGauss<1> quadrature(fe_.degree + 1);
  dealii::FEValues<1> fe_values(fe_, quadrature,
                                dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                                    dealii::update_JxW_values);
  const unsigned int nd = fe_.n_dofs_per_cell(), nq = quadrature.size();
  qp_ = QuadratureHistory();
  qp_.n_q = nq;
  qp_.dofs_per_cell = nd;
  std::vector<dealii::types::global_dof_index> local(nd);
  const double x_lo = settings_.geometry.lower(), x_hi = settings_.geometry.upper();
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    cell->get_dof_indices(local);
    for (unsigned int i = 0; i < nd; ++i) qp_.dofs.push_back(local[i]);
    // FE_Q numbers the two vertex dofs first: local dof f sits on face f.
    for (unsigned int f = 0; f < 2; ++f)
      if (cell->at_boundary(f)) {
        const double xf = cell->vertex(f)[0];
        (std::abs(xf - x_lo) < std::abs(xf - x_hi) ? lower_dof_ : upper_dof_) = local[f];
      }
    for (unsigned int q = 0; q < nq; ++q) {
      const double x = fe_values.quadrature_point(q)[0];
      qp_.x.push_back(x);
      qp_.wJxW.push_back(weight(x) * fe_values.JxW(q));
      qp_.k.push_back(curvature(x));
      for (unsigned int i = 0; i < nd; ++i) {
        qp_.phi.push_back(fe_values.shape_value(i, q));
        qp_.dphi.push_back(fe_values.shape_grad(i, q)[0]);
      }
    }
  }
  const std::size_t np = qp_.size();
  qp_.y.resize(np);
  qp_.y_trial.resize(np);
  qp_.g.assign(np, 0.0);
  qp_.g_trial.assign(np, 0.0);
  qp_.sigma.assign(np, Mat3::Zero());
  qp_.sigma_trial.assign(np, Mat3::Zero());
  dsdg_.assign(np, 0.0);
  tangent_in_hand_ = false;
  stats_.cells = int(triangulation_.n_active_cells());
  stats_.dofs = int(n);
  stats_.max_cells = std::max(stats_.max_cells, stats_.cells);
}

namespace {
// u and gamma_dot = u' - k u of the field v at point p.
inline void point_values(const QuadratureHistory& qp, const dealii::Vector<double>& v, std::size_t p, double& u,
                         double& g) {
  const std::size_t c = p / qp.n_q, nd = qp.dofs_per_cell;
  const unsigned* dofs = &qp.dofs[c * nd];
  const double* phi = &qp.phi[p * nd];
  const double* dphi = &qp.dphi[p * nd];
  double val = 0, der = 0;
  for (std::size_t i = 0; i < nd; ++i) {
    val += v[dofs[i]] * phi[i];
    der += v[dofs[i]] * dphi[i];
  }
  u = val;
  g = der - qp.k[p] * val;
}
}  // namespace

std::pair<double, double> CouetteSolver::wall_speeds(double t, bool left) const {
  if (mms_.lower_wall || mms_.upper_wall)
    return {mms_.lower_wall ? mms_.lower_wall(t) : 0.0, mms_.upper_wall ? mms_.upper_wall(t) : 0.0};
  const WallMotion motion(settings_.boundary);
  const double U = left ? motion.before(t) : motion.after(t);
  return lower_moves() ? std::make_pair(U, 0.0) : std::make_pair(0.0, U);
}

std::pair<double, double> CouetteSolver::step_end_reactions() const {
  const double rho = settings_.material.density;
  const double inv_h = have_history_ && h_prev_ > 0 ? 1.0 / h_prev_ : 0.0;
  const unsigned int nd = qp_.dofs_per_cell;
  double r0 = 0, r1 = 0;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    const std::size_t c = p / qp_.n_q;
    double un, gn, um, gm;
    point_values(qp_, u_n_, p, un, gn);
    point_values(qp_, u_nm1_, p, um, gm);
    const double ut = (un - um) * inv_h;
    for (unsigned int i = 0; i < nd; ++i) {
      const unsigned dof = qp_.dofs[c * nd + i];
      if (dof != lower_dof_ && dof != upper_dof_) continue;
      const double phi = qp_.phi[p * nd + i], gphi = qp_.dphi[p * nd + i] - qp_.k[p] * phi;
      (dof == lower_dof_ ? r0 : r1) += (rho * ut * phi + qp_.sigma[p](0, 1) * gphi) * qp_.wJxW[p];
    }
  }
  return {-r0 / weight(settings_.geometry.lower()), r1 / weight(settings_.geometry.upper())};
}

// The mesh is refined and coarsened in passes of one level (deal.II 1D: no hanging nodes)
// until the rule is met, then the state of t_n moves from the old mesh to the final one:
// the velocities u_n and u_{n-1} (the BDF2 history) by evaluating the old field at the new
// nodes (exact where cells were refined), the constitutive state by its Gauss-point
// polynomials (fem/common/gauss_transfer.h); gamma_dot at t_n is that of the moved u_n and the
// stress that of the moved state at it, so the next step starts from a consistent t_n. The
// controller's history is shifted by the change of the wall stresses the new mesh gives at
// t_n (step_control.h), so a change of the mesh is not taken for an error of the step.
bool CouetteSolver::adapt_mesh() {
  std::vector<std::size_t> order(qp_.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = p;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return qp_.x[a] < qp_.x[b]; });
  std::vector<double> xs, gs, ss;
  for (const std::size_t p : order) {
    xs.push_back(qp_.x[p]);
    gs.push_back(qp_.g[p]);
    ss.push_back(qp_.y[p][3]);  // the structural shear stress (what relaxes at the |gamma_dot| rate)
  }
  const auto zeros = shear_rate_zeros(xs, gs, ss);
  // Coarsening looks at the zeros of the last kZeroMemory steps: a zero near the resolution of
  // the mesh can exist on one mesh and not on the refined one, and without the memory the mesh
  // would flip between the two.
  recent_zeros_.push_back(zeros);
  if (recent_zeros_.size() > kZeroMemory) recent_zeros_.erase(recent_zeros_.begin());
  std::vector<ShearRateZero> remembered;
  for (const auto& z : recent_zeros_) remembered.insert(remembered.end(), z.begin(), z.end());

  const unsigned int nd = fe_.n_dofs_per_cell();
  const int nq = qp_.n_q;
  std::vector<double> old_cells, old_un, old_unm1, old_state;
  std::pair<double, double> old_reactions;
  bool changed = false;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    // Coarsening in the first pass only: one level per change is enough, the mesh is checked
    // after every step; further passes refine toward the zeros.
    for (const auto& cell : triangulation_.active_cell_iterators()) {
      const double a = cell->vertex(0)[0], b = cell->vertex(1)[0];
      if (cell->level() < kMaxLevel && kink_rule_.refine(a, b, zeros))
        cell->set_refine_flag();
      else if (pass == 0 && cell->level() > 0 &&
               kink_rule_.may_coarsen(cell->parent()->vertex(0)[0], cell->parent()->vertex(1)[0], remembered))
        cell->set_coarsen_flag();
    }
    triangulation_.prepare_coarsening_and_refinement();
    bool flagged = false;
    for (const auto& cell : triangulation_.active_cell_iterators())
      flagged = flagged || cell->refine_flag_set() || cell->coarsen_flag_set();
    if (!flagged) break;
    if (!changed) {
      // The state at t_n on the mesh it was computed on (cells in the order of qp_).
      dealii::Vector<double> local(nd);
      for (const auto& cell : dof_handler_.active_cell_iterators()) {
        old_cells.insert(old_cells.end(), {cell->vertex(0)[0], cell->vertex(1)[0]});
        cell->get_dof_values(u_n_, local);
        old_un.insert(old_un.end(), local.begin(), local.end());
        cell->get_dof_values(u_nm1_, local);
        old_unm1.insert(old_unm1.end(), local.begin(), local.end());
      }
      for (const auto& y : qp_.y) old_state.insert(old_state.end(), y.data(), y.data() + y.size());
      old_reactions = step_end_reactions();
      changed = true;
    }
    triangulation_.execute_coarsening_and_refinement();
  }
  if (!changed) return false;
  for (const auto& cell : triangulation_.active_cell_iterators()) cell->clear_coarsen_flag();
  const int components = int(qp_.y.front().size());
  const dealii::QGauss<1> gauss(nq);
  GaussLayout layout;
  for (int q = 0; q < nq; ++q) {
    layout.points.push_back(gauss.point(q)[0]);
    layout.weights.push_back(gauss.weight(q));
  }

  setup_system();
  ++stats_.remeshes;
  // Velocities: the old field at the new nodes.
  std::vector<std::size_t> by_left(old_cells.size() / 2);
  for (std::size_t c = 0; c < by_left.size(); ++c) by_left[c] = c;
  std::sort(by_left.begin(), by_left.end(), [&](auto a, auto b) { return old_cells[2 * a] < old_cells[2 * b]; });
  auto old_field = [&](const std::vector<double>& values, double x) {
    auto it = std::upper_bound(by_left.begin(), by_left.end(), x,
                               [&](double v, std::size_t c) { return v < old_cells[2 * c]; });
    const std::size_t c = it == by_left.begin() ? by_left.front() : *(it - 1);
    const double a = old_cells[2 * c], b = old_cells[2 * c + 1];
    const dealii::Point<1> xi(std::clamp((x - a) / (b - a), 0.0, 1.0));
    double v = 0;
    for (unsigned int i = 0; i < nd; ++i) v += values[c * nd + i] * fe_.shape_value(i, xi);
    return v;
  };
  std::vector<dealii::Point<1>> support(dof_handler_.n_dofs());
  dealii::DoFTools::map_dofs_to_support_points(dealii::MappingQ1<1>(), dof_handler_, support);
  for (unsigned int i = 0; i < support.size(); ++i) {
    u_n_[i] = old_field(old_un, support[i][0]);
    u_nm1_[i] = old_field(old_unm1, support[i][0]);
  }
  u_ = u_n_;
  have_history2_ = false;  // u_nm2_ is not carried to the new mesh
  // Constitutive state: the Gauss-point polynomials.
  std::vector<double> new_cells;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    new_cells.insert(new_cells.end(), {cell->vertex(0)[0], cell->vertex(1)[0]});
  const std::vector<double> state = transfer_gauss_values(old_cells, new_cells, layout, components, old_state);
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    qp_.y[p] = Eigen::Map<const constitutive::State>(&state[p * components], components);
    double u, g;
    point_values(qp_, u_n_, p, u, g);
    qp_.g[p] = g;
    qp_.sigma[p] = model_.stress(qp_.y[p], simple_shear(g));
  }
  qp_.y_trial = qp_.y;
  qp_.g_trial = qp_.g;
  qp_.sigma_trial = qp_.sigma;
  const auto new_reactions = step_end_reactions();
  estimate_history_.shift({new_reactions.first - old_reactions.first, new_reactions.second - old_reactions.second});
  return true;
}

void CouetteSolver::set_initial_state() {
  // Nodal interpolation (FE_Q support points) of the initial velocity.
  std::vector<dealii::Point<1>> support(dof_handler_.n_dofs());
  dealii::DoFTools::map_dofs_to_support_points(dealii::MappingQ1<1>(), dof_handler_, support);
  const bool steady = settings_.boundary.initial_steady && !mms_.initial_velocity;
  for (unsigned int i = 0; i < support.size(); ++i) {
    const double x = support[i][0];
    u_[i] = mms_.initial_velocity ? mms_.initial_velocity(x) : steady ? steady_velocity(x) : 0.0;
  }
  const auto [lo, up] = wall_speeds(0.0, true);
  u_[lower_dof_] = lo;
  u_[upper_dof_] = up;
  const double phi = settings_.material.volume_fraction;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    double u, g;
    point_values(qp_, u_, p, u, g);
    qp_.g[p] = g;
    const Mat3 L = simple_shear(g);
    qp_.y[p] = steady ? model_.steady_state(L, phi) : model_.rest_state(phi);
    qp_.sigma[p] = model_.stress(qp_.y[p], L);
  }
  u_n_ = u_;
  u_nm1_ = u_;
  have_history_ = false;
  have_history2_ = false;
}

// A jump of the wall speed at t: for rho > 0 the interior velocity is continuous, only the wall
// values jump; where that changes gamma_dot (the wall cells) Model::jump applies the
// instantaneous c4 (D+ - D-) jump of the stress. The BDF2 history restarts.
void CouetteSolver::apply_jump(double t) {
  const auto [lo, up] = wall_speeds(t, false);
  u_[lower_dof_] = lo;
  u_[upper_dof_] = up;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    double u, g;
    point_values(qp_, u_, p, u, g);
    if (g == qp_.g[p]) continue;
    model_.jump(qp_.y[p], simple_shear(qp_.g[p]), simple_shear(g));
    qp_.g[p] = g;
    qp_.sigma[p] = model_.stress(qp_.y[p], simple_shear(g));
  }
  u_n_ = u_;
  u_nm1_ = u_;
  have_history_ = false;
  have_history2_ = false;
  tangent_in_hand_ = false;
}

// Residual of the step at the current iterate u_ (all rows; the wall rows are the reactions):
//   R_i = integral [rho (a0 u + history) phi_i + s gamma_dot(phi_i) - f phi_i] w dx.
// Returns the largest interior residual; `scale` is the largest sum of the magnitudes of the
// terms of an interior row (the relative tolerance refers to it).
double CouetteSolver::assemble_residual(double t1, double h, const BdfCoefficients& bdf, double& scale,
                                        bool want_tangent) {
  const double rho = settings_.material.density;
  const unsigned int nd = qp_.dofs_per_cell, nq = qp_.n_q;
  residual_ = 0;
  std::vector<double> magnitude(residual_.size(), 0.0);
  for (std::size_t c = 0; c < qp_.cells(); ++c) {
    const unsigned* local = &qp_.dofs[c * nd];
    for (unsigned int q = 0; q < nq; ++q) {
      const std::size_t p = c * nq + q;
      double u, g, hist, dummy;
      point_values(qp_, u_, p, u, g);
      point_values(qp_, history_, p, hist, dummy);
      qp_.g_trial[p] = g;
      const bool difference = settings_.discretization.difference_tangent;
      update_point(p, g, h, qp_.y_trial[p], qp_.sigma_trial[p], want_tangent && !difference ? &dsdg_[p] : nullptr);
      const double s = qp_.sigma_trial[p](0, 1);
      if (want_tangent && difference) dsdg_[p] = difference_tangent(p, h);
      const double ut = bdf.a0 * u + hist;
      const double f = mms_.body_force ? mms_.body_force(qp_.x[p], t1) : 0.0;
      const double wj = qp_.wJxW[p], k = qp_.k[p];
      const double* phi = &qp_.phi[p * nd];
      const double* dphi = &qp_.dphi[p * nd];
      for (unsigned int i = 0; i < nd; ++i) {
        const double inertia = rho * ut * phi[i] * wj, internal = s * (dphi[i] - k * phi[i]) * wj,
                     body = f * phi[i] * wj;
        residual_[local[i]] += inertia + internal - body;
        magnitude[local[i]] += std::abs(inertia) + std::abs(internal) + std::abs(body);
      }
    }
  }
  double norm = 0;
  scale = 0;
  for (unsigned int i = 0; i < residual_.size(); ++i) {
    if (!std::isfinite(residual_[i])) return NAN;  // std::max would drop a NaN
    if (i == lower_dof_ || i == upper_dof_) continue;
    norm = std::max(norm, std::abs(residual_[i]));
    scale = std::max(scale, magnitude[i]);
  }
  return norm;
}

// The integration step at point p to shear rate g over h, L linear in time over the step
// (NumericalError names the point).
void CouetteSolver::update_point(std::size_t p, double g, double h, constitutive::State& y, Mat3& sigma, double* dsdg) {
  constitutive::Tangent tangent;
  tangent.columns = constitutive::Tangent::shear_xy;
  y = qp_.y[p];
  const Mat3 L1 = simple_shear(g);
  const auto r = constitutive::update_stress(*integrator_, model_, y, simple_shear(qp_.g[p]), L1, h,
                                             dsdg ? &tangent : nullptr);
  if (!r.ok) {
    std::ostringstream m;
    m << r.message << " (stress update at x = " << qp_.x[p] << ")";
    throw NumericalError(m.str());
  }
  sigma = model_.stress(y, L1);
  if (dsdg) *dsdg = tangent.dsigma_dL(3, 1);  // Voigt xy row, L_xy column
  ++stats_.stress_updates;
}

// The baseline to the consistent tangent (Discretization/difference_tangent): d sigma_xy /
// d gamma_dot at point p as a one-sided difference of the stress update from the trial state
// (one extra update per point, accurate to ~1e-7 relative).
double CouetteSolver::difference_tangent(std::size_t p, double h) {
  const double g = qp_.g_trial[p];
  const double dg = 1e-7 * std::max({std::abs(g), std::abs(qp_.g[p]), gamma_scale_});
  constitutive::State y;
  Mat3 sigma;
  update_point(p, g + dg, h, y, sigma);
  return (sigma(0, 1) - qp_.sigma_trial[p](0, 1)) / dg;
}

// Jacobian of the residual: rho a0 M + integral (d s / d gamma_dot) gamma_dot(phi_i) gamma_dot(phi_j) w dx.
// Only d sigma_xy / d L_xy of the consistent tangent enters (dsdg_, taken with a residual:
// the column the integration step returned with the trial stress, or difference_tangent).
void CouetteSolver::assemble_matrix(const BdfCoefficients& bdf) {
  const double rho = settings_.material.density;
  const unsigned int nd = qp_.dofs_per_cell, nq = qp_.n_q;
  system_matrix_ = 0;
  dealii::FullMatrix<double> cell_matrix(nd, nd);
  std::vector<dealii::types::global_dof_index> local(nd);
  std::vector<double> gi(nd);
  for (std::size_t c = 0; c < qp_.cells(); ++c) {
    cell_matrix = 0;
    for (unsigned int i = 0; i < nd; ++i) local[i] = qp_.dofs[c * nd + i];
    for (unsigned int q = 0; q < nq; ++q) {
      const std::size_t p = c * nq + q;
      const double dsdg = dsdg_[p];
      const double wj = qp_.wJxW[p], k = qp_.k[p];
      const double* phi = &qp_.phi[p * nd];
      const double* dphi = &qp_.dphi[p * nd];
      for (unsigned int i = 0; i < nd; ++i) gi[i] = dphi[i] - k * phi[i];
      for (unsigned int i = 0; i < nd; ++i)
        for (unsigned int j = 0; j < nd; ++j)
          cell_matrix(i, j) += (rho * bdf.a0 * phi[i] * phi[j] + dsdg * gi[i] * gi[j]) * wj;
    }
    system_matrix_.add(local, cell_matrix);
  }
}

void CouetteSolver::solve() {
  dealii::Vector<double> rhs(residual_);
  rhs *= -1.0;
  std::map<dealii::types::global_dof_index, double> fixed = {{lower_dof_, 0.0}, {upper_dof_, 0.0}};
  du_ = 0;
  dealii::MatrixTools::apply_boundary_values(fixed, system_matrix_, du_, rhs, true);
  // Band LU: the matrix copied into band storage (bandwidths of the sparsity pattern,
  // setup_system).
  direct_.reset(int(system_matrix_.m()), lower_bandwidth_, upper_bandwidth_);
  for (auto e = system_matrix_.begin(); e != system_matrix_.end(); ++e)
    if (e->value() != 0) direct_.set(int(e->row()), int(e->column()), e->value());
  if (!direct_.factorize()) throw NumericalError("the Newton matrix cannot be factorized (singular or not finite)");
  du_ = rhs;
  direct_.solve(du_.begin());
}

double CouetteSolver::newton_tolerance() const {
  return 1e-3 * settings_.discretization.tolerance * stress_scale_ *
         std::max(weight(settings_.geometry.lower()), weight(settings_.geometry.upper()));
}

bool CouetteSolver::step(double t, double h, bool bdf2) {
  const double t1 = t + h;
  const BdfCoefficients bdf = bdf2 ? BdfCoefficients::bdf2(h, h_prev_) : BdfCoefficients::euler(h);
  // history = a1 u_n + a2 u_{n-1}; predictor: the quadratic through the last three step ends
  // where they belong to this stretch between jumps and this mesh, else the line through the
  // last two. The quadratic's error is third order, one more than the line's, so the first
  // residual is smaller and Newton stops an iteration earlier on more steps (each iteration is
  // a stress update at every quadrature point, most of a step's cost).
  history_.equ(bdf.a1, u_n_);
  u_ = u_n_;
  if (bdf2) {
    history_.add(bdf.a2, u_nm1_);
    if (have_history2_) {
      // Lagrange weights at t_n + h of the nodes t_n, t_n - h1, t_n - h1 - h2.
      const double h1 = h_prev_, h2 = h_prev2_;
      const double l0 = (h + h1) * (h + h1 + h2) / (h1 * (h1 + h2)), l1 = -h * (h + h1 + h2) / (h1 * h2),
                   l2 = h * (h + h1) / ((h1 + h2) * h2);
      u_ *= l0;
      u_.add(l1, u_nm1_, l2, u_nm2_);
    } else {
      u_.add(h / h_prev_, u_n_);
      u_.add(-h / h_prev_, u_nm1_);
    }
  }
  const auto [lo, up] = wall_speeds(t1, true);
  u_[lower_dof_] = lo;
  u_[upper_dof_] = up;
  bool small_update = false;
  const double u_scale = std::max({std::abs(lo), std::abs(up), u_n_.linfty_norm(), 1e-300});
  // Error-controlled steps stop Newton on the residual in stress units (a row is a stress
  // times the weight) at 1e-3 of the tolerance: the test relative to the row scale, which
  // rho u / h dominates for small h, left an error floor far above small tolerances.
  const double tol = settings_.discretization.tolerance;
  const double absolute = tol > 0 ? newton_tolerance() : 0.0;
  double previous = INFINITY;  // the residual norm of the last iteration
  for (int it = 0; it < 25; ++it) {
    double scale = 0, norm = 0;
    try {
      // The consistent tangent costs about as much as the stress update itself, and it changes
      // little from one step to the next (the Newton matrix's rho a0 M part, the one that
      // follows h, is always current): it is taken with a residual only when none is in hand
      // (the first step, after a jump of the wall speed, a new mesh or a failed step) or when
      // the iterations with the one in hand contract by less than kSlowContraction; otherwise
      // the matrix keeps the tangent of an earlier step (a chord iteration). After a negligible
      // Newton update this residual is the last: no tangent needed.
      bool with_tangent = !small_update && !tangent_in_hand_;
      norm = assemble_residual(t1, h, bdf, scale, with_tangent);
      if (!std::isfinite(norm)) {
        failure_ = "non-finite residual";
        return false;
      }
      if (small_update || (tol > 0 ? norm <= absolute : norm <= 1e-10 * scale)) {
        stats_.newton_iterations += it;
        return true;
      }
      if (!with_tangent && norm > kSlowContraction * previous) {
        norm = assemble_residual(t1, h, bdf, scale, true);
        with_tangent = true;
      }
      tangent_in_hand_ = tangent_in_hand_ || with_tangent;
      previous = norm;
      assemble_matrix(bdf);
      solve();
    } catch (const NumericalError& e) {
      failure_ = e.what();
      tangent_in_hand_ = false;
      return false;
    }
    u_ += du_;
    const double dn = du_.linfty_norm();
    if (!std::isfinite(dn)) {
      failure_ = "non-finite Newton update";
      tangent_in_hand_ = false;
      return false;
    }
    small_update = dn <= 1e-13 * u_scale;
  }
  tangent_in_hand_ = false;
  failure_ = "Newton did not converge in 25 iterations";
  return false;
}

WallSample CouetteSolver::wall_sample(double t) {
  const double x0 = settings_.geometry.lower(), x1 = settings_.geometry.upper();
  const bool cyl = settings_.geometry.type == CouetteGeometry::cylindrical;
  WallSample w;
  w.t = t;
  const double R0 = residual_[lower_dof_], R1 = residual_[upper_dof_];
  std::tie(w.s_lower, w.s_upper) = wall_stresses();
  w.time_step = h_prev_;
  if (cyl) {
    w.torque_lower = -2 * M_PI * x0 * x0 * w.s_lower;
    w.torque_upper = 2 * M_PI * x1 * x1 * w.s_upper;
  }
  w.wall_speed = lower_moves() ? u_[lower_dof_] : u_[upper_dof_];
  const double rho = settings_.material.density;
  double stress_power = 0;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    double u, g;
    point_values(qp_, u_, p, u, g);
    const double m = cyl ? qp_.x[p] : 1.0;  // r^2 dr = r * (r dr)
    w.momentum += rho * u * m * qp_.wJxW[p];
    w.kinetic_energy += 0.5 * rho * u * u * qp_.wJxW[p];
    stress_power += qp_.sigma_trial[p](0, 1) * g * qp_.wJxW[p];
  }
  const double wall_power = R1 * u_[upper_dof_] + R0 * u_[lower_dof_];
  const double force = cyl ? x1 * R1 + x0 * R0 : R1 + R0;
  // Trapezoid over the step from the previous sample (integrated quantities).
  const double dt = t - last_.t;
  w.wall_work = last_.wall_work + 0.5 * dt * (wall_power + last_wall_power_);
  w.stress_work = last_.stress_work + 0.5 * dt * (stress_power + last_stress_power_);
  w.wall_impulse = last_.wall_impulse + 0.5 * dt * (force + last_force_);
  last_wall_power_ = wall_power;
  last_stress_power_ = stress_power;
  last_force_ = force;
  w.error_estimate = estimated_error(w);
  return w;
}

std::pair<double, double> CouetteSolver::wall_stresses() const {
  // Reactions: R_upper = w(x1) s(x1), R_lower = -w(x0) s(x0).
  return {-residual_[lower_dof_] / weight(settings_.geometry.lower()),
          residual_[upper_dof_] / weight(settings_.geometry.upper())};
}

Profile CouetteSolver::profile(double t) const {
  Profile pr;
  pr.t = t;
  std::vector<std::size_t> order(qp_.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = p;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return qp_.x[a] < qp_.x[b]; });
  for (const std::size_t p : order) {
    double u, g;
    point_values(qp_, u_, p, u, g);
    const Mat3& s = qp_.sigma[p];
    pr.x.push_back(qp_.x[p]);
    pr.u.push_back(u);
    pr.gamma_dot.push_back(g);
    pr.sxx.push_back(s(0, 0));
    pr.syy.push_back(s(1, 1));
    pr.szz.push_back(s(2, 2));
    pr.sxy.push_back(s(0, 1));
  }
  return pr;
}

void CouetteSolver::initial_reactions() {
  residual_ = 0;
  const unsigned int nd = qp_.dofs_per_cell;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    const std::size_t c = p / qp_.n_q;
    for (unsigned int i = 0; i < nd; ++i)
      residual_[qp_.dofs[c * nd + i]] +=
          qp_.sigma[p](0, 1) * (qp_.dphi[p * nd + i] - qp_.k[p] * qp_.phi[p * nd + i]) * qp_.wJxW[p];
  }
  qp_.sigma_trial = qp_.sigma;
  u_ = u_n_;
}

void CouetteSolver::accept(double t1, double h) {
  have_history2_ = have_history_;
  h_prev2_ = h_prev_;
  u_nm2_.swap(u_nm1_);
  u_nm1_.swap(u_n_);
  u_n_ = u_;
  for (std::size_t p = 0; p < qp_.size(); ++p) {
    qp_.y[p] = qp_.y_trial[p];
    qp_.g[p] = qp_.g_trial[p];
    qp_.sigma[p] = qp_.sigma_trial[p];
  }
  h_prev_ = h;
  have_history_ = true;
  ++stats_.steps;
  for (unsigned int i = 0; i < u_.size(); ++i)
    if (!std::isfinite(u_[i])) {
      std::ostringstream m;
      m << "non-finite velocity at t = " << t1 << ", dof " << i;
      throw NumericalError(m.str());
    }
  // The message is built only for a point that fails (formatting it for every point cost
  // a tenth of a run).
  for (std::size_t p = 0; p < qp_.size(); ++p)
    if (!qp_.y[p].allFinite()) {
      std::ostringstream where;
      where << "at t = " << t1 << ", x = " << qp_.x[p];
      constitutive::check_finite(qp_.y[p], where.str());
    }
}

double CouetteSolver::solve_step(double t, double h) {
  const double dt = settings_.discretization.time_step;
  int cuts = 0;
  while (!step(t, h, have_history_ && h / h_prev_ <= BdfCoefficients::max_ratio)) {
    ++stats_.step_cuts;
    // The smallest step worth trying: below it t + h no longer resolves the history.
    if (++cuts > 30 || 0.25 * h < 1e-9 * dt) {
      std::ostringstream m;
      m << "the step from t = " << t << " failed down to h = " << h << ": " << failure_;
      throw NumericalError(m.str());
    }
    h *= 0.25;
  }
  return h;
}

double CouetteSolver::fixed_step(double t, double h) {
  h = solve_step(t, h);
  accept(t + h, h);
  return h;
}

// The step is solved, its local error estimated from the last three step ends (Milne's
// device on the two wall stresses) and the step retried smaller while the error exceeds the
// allowed one. Allowed: Tolerance * max(stress scale, |s|) (relative to the value, with the
// steady stress as the floor: just after a jump the wall stress is many times the scale) times
// h / (t + h - t_jump), error per unit step on the time since the last jump. Per unit step
// makes the accumulated error proportional to the tolerance (error per step leaves it ~
// Tolerance^(2/3) and the table of docs/flow.md off by the number of steps); on the time since
// the jump, because there the steps grow geometrically and a fixed unit would stall them.
// A rejection changes nothing at t_n (accept() moves the state), so the retry starts from the
// same solution. Steps at or below the first step after a jump are accepted.
double CouetteSolver::controlled_step(double t, double h, StepController& controller, double& next_h) {
  const auto& d = settings_.discretization;
  // No step shorter than the first after a jump: neither by rejection nor by the controller's
  // next step (after the dense-law cessation at Tolerance 1e-6 the steps shrank from there to
  // 1e-16, where the wall reactions, rho (u - u_n) / h in the residual, are round-off).
  const double h_min = h_jump_;
  // A local error below the accuracy the step is solved to is the solve's, not the step's:
  // Newton stops at a residual of newton_tolerance() (a wall stress times the wall's weight),
  // which leaves the wall stresses uncertain by about as much, and Milne's difference
  // amplifies that by ~1.5. Below kSolveNoise times it the step is not refined: with the
  // per-unit-step criterion alone, a wall the layer has not reached yet (its stress constant
  // but for the solve's noise) held the steps after a jump at the first step's length for
  // ever (planar dense reversal at Tolerance 1e-7: 3e-11 for minutes). It bites only where
  // h / (t - t_jump) < kSolveNoise * 1e-3 / kToleranceUnit, far below the steps' growth.
  constexpr double kSolveNoise = 10;
  const double solve_noise[2] = {kSolveNoise * newton_tolerance() / weight(settings_.geometry.lower()),
                                 kSolveNoise * newton_tolerance() / weight(settings_.geometry.upper())};
  for (;;) {
    h = solve_step(t, h);
    const auto [s0, s1] = wall_stresses();
    controlled_.assign({s0, s1});
    double err = 0;
    if (estimate_history_.ready()) {
      estimate_history_.local_error(t + h, controlled_, local_error_);
      const double allowed = d.tolerance * kToleranceUnit * h / (t + h - t_jump_);
      for (std::size_t i = 0; i < local_error_.size(); ++i)
        err = std::max(err, std::abs(local_error_[i]) /
                                std::max(allowed * std::max(stress_scale_, std::abs(controlled_[i])), solve_noise[i]));
    }
    if (err > 1 && h > h_min) {
      ++stats_.rejected_steps;
      h = std::max(h_min, controller.rejected(h, err));
      continue;
    }
    accept(t + h, h);
    estimate_history_.push(t + h, controlled_);
    next_h = std::max(h_min, controller.accepted(h, err));
    return h;
  }
}

void CouetteSolver::set_companion(std::vector<WallSample> samples, double ratio) {
  companion_ = std::move(samples);
  companion_ratio_ = ratio;
}

// The companion (the same scene at companion_ratio_ times the tolerance) at t, from its
// samples after the last jump: exact at common step ends (the jumps and the end, which both
// runs hit), else the cubic through its four nearest samples (its interpolation error is of
// the order of the companion's local error, below the error estimated).
double CouetteSolver::estimated_error(const WallSample& w) const {
  if (companion_.empty()) return 0;
  const double eps = 1e-12 * std::max(1.0, settings_.boundary.end_time);
  auto it = std::lower_bound(companion_.begin(), companion_.end(), w.t - eps,
                             [](const WallSample& c, double t) { return c.t < t; });
  std::pair<double, double> s;
  if (it != companion_.end() && std::abs(it->t - w.t) <= eps) {
    s = {it->s_lower, it->s_upper};
  } else {
    // Samples strictly after the last jump and up to the next (the row at a jump is the left
    // limit).
    const auto next = std::upper_bound(jumps_.begin(), jumps_.end(), w.t - eps);
    const double after = next == jumps_.begin() ? -INFINITY : *(next - 1) + eps;
    const double until = next == jumps_.end() ? INFINITY : *next + eps;
    auto by_time = [](const WallSample& c, double t) { return c.t < t; };
    const auto first = std::lower_bound(companion_.begin(), companion_.end(), after, by_time);
    const auto last = std::lower_bound(companion_.begin(), companion_.end(), until, by_time);
    const std::ptrdiff_t lo = first - companion_.begin(), n = last - companion_.begin();
    const std::ptrdiff_t m = std::min<std::ptrdiff_t>(4, n - lo);  // points of the interpolant
    if (m < 1) return 0;
    const std::ptrdiff_t i = std::clamp<std::ptrdiff_t>((it - companion_.begin()) - m / 2, lo, n - m);
    s = {0.0, 0.0};
    for (std::ptrdiff_t j = i; j < i + m; ++j) {
      double l = 1;
      for (std::ptrdiff_t k = i; k < i + m; ++k)
        if (k != j) l *= (w.t - companion_[k].t) / (companion_[j].t - companion_[k].t);
      s.first += l * companion_[j].s_lower;
      s.second += l * companion_[j].s_upper;
    }
  }
  // The error is proportional to the tolerance: e = (s_companion - s) / (ratio - 1) (a finer
  // companion, ratio < 1, divides by a negative number: the magnitude is the estimate).
  return std::max(std::abs(s.first - w.s_lower), std::abs(s.second - w.s_upper)) / std::abs(companion_ratio_ - 1);
}

// With Cells = 0 and a law that needs it (fem::needs_wall_layer) the moving-wall cell is small
// (fem::mesh_for_tolerance) and the layer a jump starts in it must be followed from its first
// instants: a first step longer than the cell's diffusion time rho h^2 / eta (eta the
// instantaneous viscosity, the stress a jump from rest gives over its shear rate) lets the wall
// cell shear the structure as no thin layer does, and
// the dense law remembers it (docs/flow.md, Known limits: 6e-4 of the wall stress on a 1e-4 wall
// cell at 24 diffusion times, 4e-5 at 0.37, 5e-7 at 0.012). kFirstStep leaves ~1/10 of the
// tolerance to it; at most 2^-20 more (a quasi-static gap has rho ~ 0).
double CouetteSolver::first_step_after_jump() const {
  constexpr double kFirstStep = 0.003;
  const auto& d = settings_.discretization;
  const double h = d.time_step / std::pow(2.0, d.switch_substeps);
  if (!(d.cells_from_tolerance && d.wall_layer == WallLayer::always)) return h;
  const double phi = settings_.material.volume_fraction;
  constitutive::State y = model_.rest_state(phi);
  Mat3 L = Mat3::Zero();
  L(0, 1) = gamma_scale_;
  model_.jump(y, Mat3::Zero(), L);
  const double eta = std::abs(model_.stress(y, L)(0, 1)) / gamma_scale_;
  double wall_cell = std::numeric_limits<double>::infinity();
  for (const auto& cell : triangulation_.active_cell_iterators()) wall_cell = std::min(wall_cell, cell->diameter());
  if (!(eta > 0) || !std::isfinite(eta)) return h;
  const double diffusion = settings_.material.density * wall_cell * wall_cell / eta;
  return std::min(h, std::max(kFirstStep * diffusion, h / std::pow(2.0, 20)));
}

// The momentum equation rho du/dt = d sigma_xy / dx is parabolic only while the stress rises
// with the shear rate at a fixed structure: with d sigma_xy / d gamma_dot < 0 (for the ZR
// family c4 / 2 < 0) the shortest waves grow fastest and without bound, and the flow runs to
// 1e150 within a few time units (a table calibrated with c4 = -306 did exactly that, from
// round-off, at t = 16 of a steady planar flow). Probed at the steady state of the nominal
// rate (the scene's own state; the point driver has no momentum equation and is not
// checked); a failed steady state is left to the run.
void CouetteSolver::check_well_posed() const {
  const double phi = settings_.material.volume_fraction, g = gamma_scale_, dg = 1e-4 * g;
  constitutive::State y;
  try {
    y = model_.steady_state(simple_shear(g), phi);
  } catch (const std::exception&) {
    return;
  }
  if (!y.allFinite()) return;
  const double s_plus = model_.stress(y, simple_shear(g + dg))(0, 1), s_minus = model_.stress(y, simple_shear(g - dg))(0, 1);
  const double eta = (s_plus - s_minus) / (2 * dg);
  const double s = std::abs(model_.stress(y, simple_shear(g))(0, 1));
  if (std::isfinite(eta) && eta < -1e-9 * s / g) {
    std::ostringstream m;
    m << "Material: the instantaneous viscosity d sigma_xy / d gamma_dot at a fixed structure is " << eta
      << " < 0 at the steady state of phi = " << phi << ", gamma_dot = " << g
      << " (for the Zhang-Rauenzahn family c4 / 2: Material/<Coefficient law>/c4, or the c4 of the table's "
         "calibration file): the Couette flow's momentum equation is then ill-posed (a negative viscosity "
         "amplifies the shortest waves without bound); the point driver (grainflow point) can still integrate it";
    throw InputError(m.str());
  }
}

CouetteResult CouetteSolver::run() {
  const double start = wall_seconds();
  setup_mesh();
  setup_system();
  set_initial_state();
  gamma_scale_ = std::max(std::abs(settings_.boundary.wall_speed) / (settings_.geometry.upper() - settings_.geometry.lower()),
                          1e-10);
  check_well_posed();
  {
    // Absolute tolerances of cvode scale with the steady stress at the nominal shear rate.
    constitutive::IntegrationSettings integration = settings_.integration;
    try {
      const Mat3 steady = model_.steady_shear_stress(gamma_scale_, settings_.material.volume_fraction);
      const double s = steady.norm();
      if (s > 0 && std::isfinite(s)) integration.stress_scale = s;
      // The unit of Discretization/Tolerance: the steady shear stress at the nominal rate.
      if (std::abs(steady(0, 1)) > 0 && std::isfinite(steady(0, 1))) stress_scale_ = std::abs(steady(0, 1));
    } catch (const std::exception&) {  // no steady state (e.g. tau infinite): scale 1
    }
    integrator_ = constitutive::create_integrator(integration);
  }

  const auto& b = settings_.boundary;
  const auto& out = settings_.output;
  const double end = b.end_time, eps = 1e-12 * std::max(1.0, end);
  std::vector<double> jumps;
  if (!(mms_.lower_wall || mms_.upper_wall)) jumps = WallMotion(b).jumps();
  jumps_ = jumps;
  // Breakpoints the step sequence hits exactly: jumps, output times, profile times, the end.
  std::vector<double> breaks = jumps, frames, profile_times;
  if (out.interval > 0)
    for (long k = 1; k * out.interval < end - eps; ++k) frames.push_back(k * out.interval);
  frames.push_back(end);
  for (const double tp : out.profiles_at)
    if (tp >= 0 && tp <= end + eps) profile_times.push_back(std::min(tp, end));
  breaks.insert(breaks.end(), frames.begin(), frames.end());
  breaks.insert(breaks.end(), profile_times.begin(), profile_times.end());
  std::sort(breaks.begin(), breaks.end());
  auto is_in = [&](const std::vector<double>& v, double t) {
    return std::any_of(v.begin(), v.end(), [&](double s) { return std::abs(s - t) <= eps; });
  };

  CouetteResult result;
  if (!out.directory.empty()) output_ = std::make_unique<CouetteOutput>(settings_, *this);

  // t = 0: the reactions of the initial stress (no inertia term).
  {
    initial_reactions();
    last_ = WallSample();
    last_ = wall_sample(0.0);
    last_.wall_work = last_.stress_work = last_.wall_impulse = 0;
    last_.row = true;
    result.wall.push_back(last_);
    if (output_) {
      output_->wall(last_);
      if (out.interval > 0 && out.vtu) output_->frame(0.0, profile(0.0));
    }
    if (is_in(profile_times, 0.0)) {
      result.profiles.push_back(profile(0.0));
      if (output_) output_->profile(result.profiles.back());
    }
  }

  kink_rule_.tolerance = settings_.discretization.tolerance;
  kink_rule_.gap = settings_.geometry.upper() - settings_.geometry.lower();
  kink_rule_.shear_rate = gamma_scale_;
  kink_rule_.stress = stress_scale_;
  const bool transient = settings_.discretization.transient_refinement;
  const double dt = settings_.discretization.time_step;
  const double h_jump = h_jump_ = first_step_after_jump();
  const bool controlled = settings_.discretization.tolerance > 0;
  // Controlled steps start like the steps after a jump: the first step has no estimate.
  double t = 0, h_goal = controlled ? h_jump : dt;
  StepController controller(BdfCoefficients::max_ratio);
  std::size_t next_jump = 0;
  Progress progress("flow", end, out.progress);
  try {
    while (t < end - eps) {
      if (next_jump < jumps.size() && std::abs(jumps[next_jump] - t) <= eps) {
        apply_jump(t);
        ++next_jump;
        h_goal = h_jump;
        t_jump_ = t;
        estimate_history_.clear();  // the wall stresses jump: no predictor across
        controller.restart();
      }
      const double bp = *std::upper_bound(breaks.begin(), breaks.end(), t + eps);
      double h = std::min(h_goal, bp - t);
      if (bp - t > h && bp - t < h + 0.5 * h_goal) h = 0.5 * (bp - t);  // no sliver before a breakpoint
      double next_h = kStepGrowth * h;
      h = controlled ? controlled_step(t, h, controller, next_h) : fixed_step(t, h);
      if (!controlled) next_h = kStepGrowth * h;
      // Rows and profiles only where the step hit its breakpoint: a first step after a jump
      // can be shorter than eps (fem::first_step_after_jump) and end "at" the jump's time.
      const bool at_break = std::abs(bp - (t + h)) <= eps;
      t = at_break ? bp : t + h;
      h_goal = std::min(dt, next_h);
      last_ = wall_sample(t);
      last_.row = out.interval == 0 || (at_break && is_in(frames, t));
      result.wall.push_back(last_);
      if (output_ && last_.row) {
        output_->wall(last_);
        if (out.interval > 0 && out.vtu) output_->frame(t, profile(t));
      }
      if (at_break && is_in(profile_times, t)) {
        result.profiles.push_back(profile(t));
        if (output_) output_->profile(result.profiles.back());
      }
      // The next step from a mesh that follows the zeros of gamma_dot at t.
      if (transient && t < end - eps) adapt_mesh();
      progress.update(t);
    }
  } catch (...) {
    if (output_) output_->close();
    throw;
  }
  progress.finish();
  if (output_) output_->close();
  stats_.run_seconds = wall_seconds() - start;
  result.stats = stats_;
  return result;
}

}  // namespace grainflow::fem

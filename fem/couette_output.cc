#include "fem/couette_output.h"

#include <deal.II/numerics/data_out.h>

#include <cstdio>
#include <sstream>

#include "fem/couette_solver.h"

namespace grainflow::fem {

CouetteOutput::CouetteOutput(const CouetteSettings& settings, const CouetteSolver& solver)
    : settings_(settings),
      solver_(solver),
      cylindrical_(settings.geometry.type == CouetteGeometry::cylindrical),
      controlled_(settings.discretization.tolerance > 0) {
  const std::string& dir = settings.output.directory;
  make_directories(dir);
  std::vector<std::string> columns =
      cylindrical_ ? std::vector<std::string>{"t", "wall_speed", "srt_inner", "srt_outer", "torque_inner",
                                              "torque_outer", "angular_momentum", "kinetic_energy"}
                   : std::vector<std::string>{"t", "wall_speed", "sxy_bottom", "sxy_top", "momentum", "kinetic_energy"};
  if (controlled_) columns.insert(columns.end(), {"time_step", "wall_stress_error_estimate"});
  wall_ = std::make_unique<CsvWriter>(dir + "/wall.csv", columns);
  profiles_ = std::make_unique<CsvWriter>(
      dir + "/profiles.csv",
      std::vector<std::string>{"t", cylindrical_ ? "r" : "y", "u", "gamma_dot", "sxx", "syy", "szz", "sxy"});
}

CouetteOutput::~CouetteOutput() { close(); }

void CouetteOutput::wall(const WallSample& w) {
  std::vector<double> row =
      cylindrical_
          ? std::vector<double>{w.t, w.wall_speed, w.s_lower, w.s_upper, w.torque_lower, w.torque_upper, w.momentum,
                                w.kinetic_energy}
          : std::vector<double>{w.t, w.wall_speed, w.s_lower, w.s_upper, w.momentum, w.kinetic_energy};
  if (controlled_) row.insert(row.end(), {w.time_step, w.error_estimate});
  wall_->row(row);
  wall_->flush();
}

void CouetteOutput::profile(const Profile& p) {
  for (std::size_t i = 0; i < p.x.size(); ++i)
    profiles_->row({p.t, p.x[i], p.u[i], p.gamma_dot[i], p.sxx[i], p.syy[i], p.szz[i], p.sxy[i]});
  profiles_->flush();
}

void CouetteOutput::frame(double t, const Profile&) {
  const auto& qp = solver_.qp_;
  const std::size_t nc = qp.cells();
  const char* names[5] = {"gamma_dot", "sxx", "syy", "szz", "sxy"};
  std::vector<dealii::Vector<double>> cell(5, dealii::Vector<double>(nc));
  for (std::size_t c = 0; c < nc; ++c)
    for (int q = 0; q < qp.n_q; ++q) {
      const std::size_t p = c * qp.n_q + q;
      const auto& s = qp.sigma[p];
      const double v[5] = {qp.g[p], s(0, 0), s(1, 1), s(2, 2), s(0, 1)};
      for (int k = 0; k < 5; ++k) cell[k][c] += v[k] / qp.n_q;
    }
  dealii::DataOut<1> data_out;
  data_out.attach_dof_handler(solver_.dof_handler_);
  data_out.add_data_vector(solver_.u_, "u");
  for (int k = 0; k < 5; ++k) data_out.add_data_vector(cell[k], names[k], dealii::DataOut<1>::type_cell_data);
  data_out.build_patches(solver_.fe_.degree);
  char name[64];
  std::snprintf(name, sizeof name, "solution-%05zu.vtu", frames_.size());
  std::ostringstream vtu;
  dealii::DataOutBase::VtkFlags flags;
  flags.print_date_and_time = false;  // a rerun writes the same files (docs/reliability.md)
  data_out.set_flags(flags);
  data_out.write_vtu(vtu);
  const std::string& dir = settings_.output.directory;
  write_file_atomic(dir + "/" + name, vtu.str());
  frames_.emplace_back(t, name);
  std::ostringstream pvd;
  dealii::DataOutBase::write_pvd_record(pvd, frames_);
  // deal.II stamps the record with the wall-clock date whatever the flags: drop that line.
  std::string record = pvd.str();
  const auto stamp = record.find("#This file was generated");
  if (stamp != std::string::npos) record.erase(stamp, record.find('\n', stamp) + 1 - stamp);
  write_file_atomic(dir + "/solution.pvd", record);
}

void CouetteOutput::close() {
  if (wall_) wall_->close();
  if (profiles_) profiles_->close();
}

}  // namespace grainflow::fem

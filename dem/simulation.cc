#include "dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>

#include "common/run_format.h"
#include "dem/checkpoint.h"
#include "dem/initial_state.h"
#include "dem/measure/groups.h"
#include "dem/scene.h"
#include "dem/threads.h"

namespace grainflow::dem {

Simulation::Simulation(const SceneConfig& scene, std::unique_ptr<Protocol> protocol) : scene_(scene) {
  validate(scene_);
  law_ = contact::make_law(contact_values(scene_.contact));
  protocol_ = protocol ? std::move(protocol) : make_protocol(shear_values(scene_.shear));
  dt_ = time_step(scene_);
  contact::LawSetup setup;
  setup.reference_reduced_mass = 0.5 * scene_.particles.mass;
  setup.time_step = dt_;
  law_->setup(setup);
  t_c_ = law_->contact_time(setup.reference_reduced_mass);
  rotations_ = law_->tangential();
  const auto& r = scene_.run;
  want_pressure_ = wants(r, "pressure");
  want_fabric_ = wants(r, "fabric");
  want_groups_ = wants(r, "groups");
  want_ages_ = wants(r, "ages");
  want_energy_ = wants(r, "energy");
  total_steps_ = long(std::llround(scene_.shear.end_time / dt_));
  sample_every_ = std::max(1L, long(std::llround(r.sample_interval / dt_)));
  // Steady window: before the switch for reversal/cessation, else the second half.
  const double ts = protocol_->switch_time();
  const double t_end = ts > 0 && ts < scene_.shear.end_time ? ts : scene_.shear.end_time;
  avg_end_ = r.average_end >= 0 ? r.average_end : t_end;
  avg_start_ = r.average_start >= 0 ? r.average_start : 0.5 * t_end;
  if (!(avg_end_ > avg_start_))
    throw InputError("Run/Average start and Run/Average end: the steady window [" + std::to_string(avg_start_) + ", " +
                     std::to_string(avg_end_) + "] is empty");
  if (want_ages_) {
    const auto edges = AgeStatistics::default_edges(t_c_, std::max(avg_end_, 10 * t_c_));
    live_ages_ = AgeStatistics(edges);
    lifetimes_ = AgeStatistics(edges);
  }
  columns_ = run_format::stress_columns(want_pressure_, want_fabric_, want_groups_, want_energy_);
  ctx_.particles = &p_;
  ctx_.box = &box_;
  ctx_.dt = dt_;
  threads_ = r.threads > 0 ? r.threads : available_threads();
  ctx_.threads = threads_;
}

Simulation::~Simulation() = default;

std::string Simulation::fingerprint() const {
  std::ostringstream s;
  s.precision(17);
  const auto& c = scene_;
  s << c.particles.number << ' ' << c.particles.radius << ' ' << c.particles.mass << ' ' << c.particles.polydispersity << ' '
    << c.particles.volume_fraction << '|' << c.contact.law << ' ' << c.contact.normal_stiffness << ' ' << c.contact.restitution
    << ' ' << c.contact.tangential_ratio << ' ' << c.contact.friction << '|' << c.shear.protocol << ' ' << c.shear.shear_rate
    << ' ' << c.shear.switch_time << ' ' << c.shear.end_time << ' ' << c.shear.amplitude << ' ' << c.shear.frequency << ' '
    << c.shear.history_file;
  // The angle and the factor (added later) only where they act, so that the fingerprints of
  // the other protocols, and their checkpoints, stay as they were.
  if (c.shear.protocol == "rotation") s << ' ' << c.shear.rotation_angle;
  if (c.shear.protocol == "rate_step") s << ' ' << c.shear.rate_factor;
  s << '|' << dt_ << ' ' << c.run.seed << ' ' << c.run.sample_interval << ' ' << c.run.skin << ' '
    << avg_start_ << ' ' << avg_end_ << ' ' << c.run.initial_fluctuation;
  for (const auto& st : c.run.statistics) s << ' ' << st;
  // Lattice scenes keep the fingerprint they had before the preparation protocols existed,
  // so that their checkpoints still resume.
  if (prepared()) {
    const auto& q = c.preparation;
    s << '|' << q.protocol << ' ' << q.start_volume_fraction << ' ' << q.mixing_time << ' ' << q.compression_time << ' '
      << q.relaxation_time << ' ' << q.kinetic_energy_threshold;
  }
  return s.str();
}

void Simulation::set_shear(double g, double angle) {
  // Homogeneous change of the imposed profile u = g (y - L_y/2)(cos theta, 0, sin theta):
  // every particle's velocity changes by u_new(y) - u_old(y); fluctuations and spins are
  // kept. (With theta = 0 throughout this is v_x += (g_new - g_old)(y - L_y/2) exactly.)
  const double dgx = g * (angle == 0.0 ? 1.0 : std::cos(angle)) - box_.gamma_dot * box_.cos_a;
  const double dgz = g * (angle == 0.0 ? 0.0 : std::sin(angle)) - box_.gamma_dot * box_.sin_a;
  const double y0 = 0.5 * box_.L.y();
  for_parts(p_.size(), threads_, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t i = b; i < e; ++i) {
      p_.v[i].x() += dgx * (p_.x[i].y() - y0);
      if (dgz != 0.0) p_.v[i].z() += dgz * (p_.x[i].y() - y0);
    }
  });
  box_.gamma_dot = g;
  box_.set_angle(angle);
  if (want_energy_) power_prev_ = shear_power();
}

double Simulation::shear_power() const {
  // -gamma_dot (sigma_yx cos + sigma_yz sin) V: contact virial of the last evaluation plus the
  // kinetic part sum m c_x v_y (and c_z v_y off the x direction).
  const bool z = box_.sin_a != 0.0;
  const auto k = reduce_parts(
      p_.size(), threads_, std::pair<double, double>{0.0, 0.0},
      [&](std::size_t b, std::size_t e) {
        double kxy = 0.0, kzy = 0.0;
        for (std::size_t i = b; i < e; ++i) kxy += p_.mass[i] * (p_.v[i].x() - box_.streaming(p_.x[i].y())) * p_.v[i].y();
        if (z)
          for (std::size_t i = b; i < e; ++i)
            kzy += p_.mass[i] * (p_.v[i].z() - box_.streaming_z(p_.x[i].y())) * p_.v[i].y();
        return std::pair<double, double>{kxy, kzy};
      },
      [](std::pair<double, double> a, std::pair<double, double> b) {
        return std::pair<double, double>{a.first + b.first, a.second + b.second};
      });
  const double along_x = ctx_.sums.virial_yx + k.first;
  if (!z) return -box_.gamma_dot * along_x;
  return -box_.gamma_dot * (box_.cos_a * along_x + box_.sin_a * (ctx_.sums.virial_yz + k.second));
}

void Simulation::rebuild_neighbours() {
  double dmax = 0.0, dsum = 0.0;
  for (double a : p_.radius) {
    dmax = std::max(dmax, 2 * a);
    dsum += 2 * a;
  }
  const std::size_t n = p_.size();
  const double skin = scene_.run.skin * dsum / double(n);
  new_slot_.clear();
  if (sorting_) {
    // Spatial re-sorting: pairs of the list then touch nearby memory (docs/dem.md).
    NeighbourList::spatial_order(p_, box_, dmax + skin, order_);
    new_slot_.resize(n);
    for (std::size_t s = 0; s < n; ++s) new_slot_[order_[s]] = std::uint32_t(s);
    p_.permute(order_);
  }
  // The shell's copy belongs to the old list: its slots go back to the store, which remap moves.
  shell_.write_back(store_);
  shell_.release();
  old_first_.swap(nl_.first);
  old_second_.swap(nl_.second);
  nl_.set_skin(skin);
  nl_.build(p_, box_, dmax + skin, threads_);
  store_.remap(old_first_, old_second_, nl_.first, nl_.second, new_slot_, n);
  for (auto& d : p_.peculiar_displacement) d.setZero();
  strain_since_build_ = 0.0;
  if (shell_.enabled()) shell_.refresh(p_, box_, nl_, store_, threads_);
}

void Simulation::note_uniform_spheres() {
  uniform_inv_mass_ = uniform_inv_inertia_ = ctx_.uniform_reduced_mass = 0.0;
  if (p_.size() == 0) return;
  if (std::all_of(p_.mass.begin(), p_.mass.end(), [&](double m) { return m == p_.mass[0]; })) {
    ctx_.uniform_reduced_mass = 0.5 * p_.mass[0];
    uniform_inv_mass_ = p_.inv_mass[0];
  }
  if (std::all_of(p_.inv_inertia.begin(), p_.inv_inertia.end(), [&](double m) { return m == p_.inv_inertia[0]; }))
    uniform_inv_inertia_ = p_.inv_inertia[0];
}

void Simulation::refresh_shell() {
  // Width in mean diameters, like the skin; the shell only saves work (contact_shell.h).
  shell_.write_back(store_);
  shell_ = ContactShell(0.0);
  const double w = scene_.run.contact_shell;
  if (!(w > 0) || p_.size() == 0) return;
  double dsum = 0.0;
  for (double a : p_.radius) dsum += 2 * a;
  shell_ = ContactShell(std::min(w, scene_.run.skin) * dsum / double(p_.size()));
  shell_.refresh(p_, box_, nl_, store_, threads_);
}

void Simulation::evaluate_forces(bool measure, bool zeroed) {
  const std::size_t n = p_.size();
  if (!zeroed) {
    for (std::size_t i = 0; i < n; ++i) p_.f[i].setZero();
    if (rotations_)
      for (std::size_t i = 0; i < n; ++i) p_.torque[i].setZero();
  }
  const double t = time();
  const bool window = in_window(t);
  ctx_.time = t;
  ctx_.measure = measure;
  ctx_.energy = want_energy_;
  ctx_.live_ages = measure && want_ages_ && window ? &live_ages_ : nullptr;
  ctx_.lifetimes = want_ages_ && window ? &lifetimes_ : nullptr;
  touching_.clear();
  ctx_.touching = measure && want_groups_ ? &touching_ : nullptr;
  ctx_.sums.clear();
  ctx_.visit = shell_.enabled() ? shell_.pair_set() : contact::whole_list(nl_, store_);
  law_->compute(ctx_);
}

double Simulation::second_kick(std::size_t b, std::size_t e) {
  const double h = 0.5 * dt_;
  const double inv_m = uniform_inv_mass_, inv_i = uniform_inv_inertia_;
  double c = 0.0;
  for (std::size_t i = b; i < e; ++i) {
    p_.v[i] += (h * (inv_m > 0 ? inv_m : p_.inv_mass[i])) * p_.f[i];
    // Every component: a NaN must not wait for the forces to carry it into x (the contact
    // shell does not visit the pairs of a particle that touches nothing).
    c += p_.v[i].x() + p_.v[i].y() + p_.v[i].z();
  }
  if (rotations_)
    for (std::size_t i = b; i < e; ++i) {
      p_.w[i] += (h * (inv_i > 0 ? inv_i : p_.inv_inertia[i])) * p_.torque[i];
      c += p_.w[i].x() + p_.w[i].y() + p_.w[i].z();
    }
  return c;
}

void Simulation::check_finite() const {
  // Positions first: a NaN spreads through the forces to the neighbours within one step,
  // but only the particle where it arose has a non-finite position.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const bool ok = pass == 0 ? p_.x[i].allFinite() : (p_.v[i].allFinite() && p_.w[i].allFinite());
      if (!ok) {
        std::ostringstream m;
        m.precision(6);
        m << "non-finite state at time step " << step_ << " (t = " << time() << "), particle " << p_.id[i] << " (x = "
          << p_.x[i].transpose() << ", v = " << p_.v[i].transpose() << "); the time step " << dt_
          << " may be too large for the contact law, or the input holds NaN";
        throw SimulationError(m.str());
      }
    }
  throw SimulationError("non-finite state at time step " + std::to_string(step_));
}

void Simulation::step() {
  const double g = protocol_->shear_rate(time());
  const double angle = protocol_->shear_angle(time());
  if (g != box_.gamma_dot || angle != box_.angle) set_shear(g, angle);
  const double gx = g * box_.cos_a, gz = g * box_.sin_a;
  const std::size_t n = p_.size();
  const double h = 0.5 * dt_, dt = dt_;
  box_.advance(dt);
  const double y0 = 0.5 * box_.L.y();
  const bool rot = rotations_;
  const bool shell = shell_.enabled();
  // Equal spheres: one inverse mass and inertia instead of two arrays streamed every step.
  const double inv_m = uniform_inv_mass_, inv_i = uniform_inv_inertia_;
  const auto max_d2 = reduce_parts(
      n, threads_, std::pair<double, double>{0.0, 0.0},
      [&](std::size_t b, std::size_t e) {
        double m2 = 0.0, s2 = 0.0;
        // Plain doubles rather than Eigen packets: writing one component of a packet and
        // reading it back stalls (dem/contact/v3.h); the arithmetic is the same.
        for (std::size_t i = b; i < e; ++i) {
          double* v = p_.v[i].data();
          double* x = p_.x[i].data();
          double* d = p_.peculiar_displacement[i].data();
          double* f = p_.f[i].data();
          const double s = h * (inv_m > 0 ? inv_m : p_.inv_mass[i]);
          v[0] += s * f[0], v[1] += s * f[1], v[2] += s * f[2];
          // The force loop adds into f: zeroed here, while it is in cache (evaluate_forces).
          f[0] = f[1] = f[2] = 0.0;
          if (rot) {
            double* w = p_.w[i].data();
            double* tq = p_.torque[i].data();
            const double sw = h * (inv_i > 0 ? inv_i : p_.inv_inertia[i]);
            w[0] += sw * tq[0], w[1] += sw * tq[1], w[2] += sw * tq[2];
            tq[0] = tq[1] = tq[2] = 0.0;
          }
          const double dy = x[1] - y0;
          d[0] += dt * (v[0] - gx * dy), d[1] += dt * v[1], d[2] += dt * (v[2] - gz * dy);
          m2 = std::max(m2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          if (shell) {
            const Vec3& r = shell_.reference(i);
            const double e0 = d[0] - r.x(), e1 = d[1] - r.y(), e2 = d[2] - r.z();
            s2 = std::max(s2, e0 * e0 + e1 * e1 + e2 * e2);
          }
          x[0] += dt * v[0], x[1] += dt * v[1], x[2] += dt * v[2];
          box_.wrap(p_.x[i], p_.v[i]);
        }
        return std::pair<double, double>{m2, s2};
      },
      [](const std::pair<double, double>& a, const std::pair<double, double>& b) {
        return std::pair<double, double>{std::max(a.first, b.first), std::max(a.second, b.second)};
      });
  strain_since_build_ += std::abs(g) * dt;
  shell_.strain_since_refresh += std::abs(g) * dt;
  strain_ += g * dt;
  if (nl_.needs_rebuild(std::sqrt(max_d2.first), strain_since_build_)) rebuild_neighbours();
  else if (shell && shell_.needs_refresh(std::sqrt(max_d2.second), shell_.strain_since_refresh))
    shell_.refresh(p_, box_, nl_, store_, threads_);
  ++step_;
  const bool sample = step_ % sample_every_ == 0;
  // The second half-kick runs inside the force loop's parallel region, on each thread's
  // particles once their forces are summed.
  ctx_.epilogue = [](void* self, std::size_t b, std::size_t e) { return static_cast<Simulation*>(self)->second_kick(b, e); };
  ctx_.epilogue_data = this;
  evaluate_forces(sample, true);
  ctx_.epilogue = nullptr;
  if (!std::isfinite(ctx_.epilogue_sum)) check_finite();
  if (want_energy_) {
    const double power = shear_power();
    work_ += 0.5 * (power_prev_ + power) * dt;
    power_prev_ = power;
    dissipated_ += ctx_.sums.dissipated_energy;
    stored_ = ctx_.sums.stored_energy;
  }
  if (sample) record_row();
}

void Simulation::compress(double target_box) {
  // Affine compression of the loose start lattice to the target box with the scene's
  // contact law and no shear, then a short relaxation; time and contact ages restart at 0.
  const double g0 = box_.gamma_dot;
  set_shear(0.0, box_.angle);
  const long steps = 4000;
  const double s = std::pow(target_box / box_.L.x(), 1.0 / steps);
  rebuild_neighbours();
  evaluate_forces(false);
  for (long k = 0; k < steps + 1000; ++k) {
    const double scale = k < steps ? s : 1.0;
    const double h = 0.5 * dt_;
    double max_d2 = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      p_.v[i] += (h * p_.inv_mass[i]) * p_.f[i];
      p_.peculiar_displacement[i] += dt_ * p_.v[i];
      max_d2 = std::max(max_d2, p_.peculiar_displacement[i].squaredNorm());
      p_.x[i] = scale * (p_.x[i] + dt_ * p_.v[i]);
      box_.wrap(p_.x[i], p_.v[i]);
    }
    if (rotations_)
      for (std::size_t i = 0; i < p_.size(); ++i) p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
    box_.L *= scale;
    if (k == steps) box_.L = Vec3(target_box, target_box, target_box);
    strain_since_build_ += 1 - scale;
    if (nl_.needs_rebuild(std::sqrt(max_d2), strain_since_build_)) rebuild_neighbours();
    evaluate_forces(false);
    for (std::size_t i = 0; i < p_.size(); ++i) p_.v[i] += (h * p_.inv_mass[i]) * p_.f[i];
    if (rotations_)
      for (std::size_t i = 0; i < p_.size(); ++i) p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
    // Keep the packing cold so that it settles instead of heating under compression.
    if (k % 50 == 0)
      for (std::size_t i = 0; i < p_.size(); ++i) {
        p_.v[i] *= 0.5;
        p_.w[i] *= 0.5;
      }
  }
  for (auto& hst : store_.history) hst.t_created = 0.0;
  Random rng(scene_.run.seed * 7919ULL + 17);
  box_.gamma_dot = g0;
  set_velocities(p_, box_, initial_fluctuation(scene_), rng);
}

void Simulation::initialise() {
  const double g0 = protocol_->shear_rate(0.0);
  if (prepared()) {
    prepare(g0);
  } else {
    const InitialState st = make_initial_state(scene_, g0, p_, box_);
    note_uniform_spheres();
    step_ = 0;
    if (st.lattice_box > st.target_box * (1 + 1e-12)) compress(st.target_box);
  }
  // Slots stay in initial order while preparing (the preparation keeps per-slot records).
  sorting_ = scene_.run.sort;
  rebuild_neighbours();
  refresh_shell();
  evaluate_forces(true);
  if (want_energy_) {
    power_prev_ = shear_power();
    stored_ = ctx_.sums.stored_energy;
    energy0_ = peculiar_kinetic_energy() + stored_;
  }
  record_row();
}

Vec3 Simulation::momentum() const {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.v[i];
  return m;
}

Vec3 Simulation::peculiar_momentum() const {
  Vec3 m = momentum();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    m.x() -= p_.mass[i] * box_.streaming(p_.x[i].y());
    m.z() -= p_.mass[i] * box_.streaming_z(p_.x[i].y());
  }
  return m;
}

double Simulation::peculiar_kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Vec3 c = box_.peculiar(p_.x[i], p_.v[i]);
    e += 0.5 * p_.mass[i] * c.squaredNorm();
    if (rotations_) e += 0.5 / p_.inv_inertia[i] * p_.w[i].squaredNorm();
  }
  return e;
}

void Simulation::record_row() {
  const double V = box_.volume();
  const auto& S = ctx_.sums;
  double k[6] = {0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Vec3 c = box_.peculiar(p_.x[i], p_.v[i]);
    const double m = p_.mass[i];
    k[0] += m * c.x() * c.x();
    k[1] += m * c.y() * c.y();
    k[2] += m * c.z() * c.z();
    k[3] += m * c.x() * c.y();
    k[4] += m * c.x() * c.z();
    k[5] += m * c.y() * c.z();
  }
  for (double& v : k) v *= -1.0 / V;
  const double* w = S.virial;
  auto sym = [&](int a, int b) { return -0.5 * (w[3 * a + b] + w[3 * b + a]) / V; };
  std::vector<double> row = {time(), box_.gamma_dot, -w[0] / V, -w[4] / V, -w[8] / V, sym(0, 1), sym(0, 2), sym(1, 2),
                             k[0], k[1], k[2], k[3], k[4], k[5], 2.0 * double(S.contacts) / double(p_.size()), strain_,
                             -0.5 * (w[1] - w[3]) / V};
  if (want_pressure_) {
    const double pc = (w[0] + w[4] + w[8]) / (3 * V), pk = -(k[0] + k[1] + k[2]) / 3;
    row.insert(row.end(), {pc + pk, pc, pk});
  }
  if (want_fabric_) {
    double A[6] = {0, 0, 0, 0, 0, 0};
    if (S.contacts > 0)
      for (int a = 0; a < 6; ++a) A[a] = S.fabric[a] / double(S.contacts);
    const double tr = (A[0] + A[1] + A[2]) / 3;
    const double dev = std::sqrt((A[0] - tr) * (A[0] - tr) + (A[1] - tr) * (A[1] - tr) + (A[2] - tr) * (A[2] - tr) +
                                 2 * (A[3] * A[3] + A[4] * A[4] + A[5] * A[5]));
    const double angle = 0.5 * std::atan2(2 * A[3], A[0] - A[1]) * 180.0 / M_PI;
    row.insert(row.end(), {A[0], A[1], A[2], A[3], A[4], A[5], dev, angle});
  }
  if (want_groups_) {
    const auto g = contact_groups(p_.size(), nl_.first, nl_.second, touching_);
    row.insert(row.end(), {double(p_.size()) / double(g.groups), double(g.largest) / double(p_.size())});
  }
  if (want_energy_) {
    const double ek = peculiar_kinetic_energy();
    row.insert(row.end(), {ek, stored_, work_, dissipated_, ek + stored_ - energy0_ + dissipated_ - work_});
  }
  rows_.push_back(std::move(row));
}

void Simulation::save(std::ostream& out) const {
  out.write("GFDEMCK2", 8);
  write_string(out, fingerprint());
  write_pod(out, step_);
  write_vector(out, p_.x);
  write_vector(out, p_.v);
  write_vector(out, p_.w);
  write_vector(out, p_.f);
  write_vector(out, p_.torque);
  write_vector(out, p_.peculiar_displacement);
  write_vector(out, p_.radius);
  write_vector(out, p_.mass);
  write_vector(out, p_.id);
  write_pod(out, box_.L);
  write_pod(out, box_.offset);
  write_pod(out, box_.gamma_dot);
  write_pod(out, box_.offset_z);
  write_pod(out, box_.angle);
  write_vector(out, nl_.first);
  write_vector(out, nl_.second);
  write_pod(out, nl_.builds);
  write_pod(out, nl_.list_radius());
  write_pod(out, nl_.skin());
  shell_.write_back(store_);
  store_.write(out);
  write_pod(out, strain_since_build_);
  write_pod(out, strain_);
  live_ages_.write(out);
  lifetimes_.write(out);
  for (double v : {work_, dissipated_, energy0_, power_prev_, stored_, ctx_.sums.virial_yx, ctx_.sums.virial_yz}) write_pod(out, v);
  const std::uint64_t nrows = rows_.size();
  write_pod(out, nrows);
  for (const auto& r : rows_) write_vector(out, r);
  if (prepared()) {
    for (double v : {prep_.start_box, prep_.target_box, prep_.mixing_rms_displacement, prep_.rest_energy, prep_.wall_seconds,
                     prep_.z_at_rest, prep_.p_at_rest})
      write_pod(out, v);
    for (long v : {prep_.mixing_steps, prep_.compression_steps, prep_.relaxation_steps, long(prep_.at_rest)}) write_pod(out, v);
  }
}

namespace {
std::string read_checkpoint_fingerprint(std::istream& in) {
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "GFDEMCK2", 8) != 0) throw InputError("not a grainflow DEM checkpoint");
  return read_string(in);
}

std::vector<std::string> fingerprint_parts(const std::string& f) {
  std::vector<std::string> parts(1);
  for (char ch : f) {
    if (ch == '|') parts.emplace_back();
    else parts.back() += ch;
  }
  return parts;
}

/// The shear protocol a fingerprint's shear part describes (its layout: fingerprint()).
std::unique_ptr<Protocol> protocol_of_fingerprint(const std::string& shear_part) {
  std::istringstream in(shear_part);
  ShearConfig c;
  in >> c.protocol >> c.shear_rate >> c.switch_time >> c.end_time >> c.amplitude >> c.frequency;
  if (!in || c.protocol == "file" || c.protocol == "oscillatory")
    throw InputError("--branch-from: the parent's protocol '" + c.protocol +
                     "' is not one a branch can start from (steady, reversal, cessation, rate_step or rotation)");
  if (c.protocol == "rotation") in >> c.rotation_angle;
  if (c.protocol == "rate_step") in >> c.rate_factor;
  return make_protocol(shear_values(c));
}
}  // namespace

void Simulation::load(std::istream& in) {
  if (read_checkpoint_fingerprint(in) != fingerprint())
    throw InputError("the checkpoint was written by a different scene; remove it or run without --resume");
  read_state(in);
}

void Simulation::load_branch(std::istream& in, const std::string& source) {
  // A branch continues the parent's state under its own protocol (docs/dem.md, "Branches").
  // It is the run this scene would have made from the start if (1) every part of the
  // fingerprint but the shear protocol agrees (particles, contact law, time step, seed,
  // sampling, skin, steady window, statistics, preparation) and (2) both protocols impose the
  // same gamma_dot and theta at every step the parent took: step() reads the protocol only at
  // the step times k dt.
  const std::string parent = read_checkpoint_fingerprint(in);
  const auto mine = fingerprint_parts(fingerprint()), theirs = fingerprint_parts(parent);
  static const char* part_names[] = {"Particles", "Contact", "Shear", "Run (time step, seed, sampling, skin, steady window, "
                                                                      "statistics)", "Preparation"};
  if (mine.size() != theirs.size())
    throw InputError("--branch-from " + source + ": the parent's Preparation differs from this scene's");
  for (std::size_t k = 0; k < mine.size(); ++k)
    if (k != 2 && mine[k] != theirs[k])
      throw InputError("--branch-from " + source + ": the parent's subsection " + part_names[std::min<std::size_t>(k, 4)] +
                       " differs from this scene's; a branch may change only the shear protocol after the parent's time");
  const auto parent_protocol = protocol_of_fingerprint(theirs[2]);
  read_state(in);
  for (long k = 0; k < step_; ++k) {
    const double t = double(k) * dt_;
    if (parent_protocol->shear_rate(t) != protocol_->shear_rate(t) || parent_protocol->shear_angle(t) != protocol_->shear_angle(t))
      throw InputError("--branch-from " + source + ": the parent (t = " + std::to_string(time()) +
                       ") and this scene impose different shear at t = " + std::to_string(t) +
                       " (gamma_dot " + std::to_string(parent_protocol->shear_rate(t)) + " against " +
                       std::to_string(protocol_->shear_rate(t)) +
                       "); a branch keeps the parent's Shear rate and its Shear/Switch time must not come before "
                       "the parent's time");
  }
  if (step_ >= total_steps_)
    throw InputError("--branch-from " + source + ": the parent is at t = " + std::to_string(time()) +
                     ", not before this scene's Shear/End time " + std::to_string(scene_.shear.end_time));
}

void Simulation::read_state(std::istream& in) {
  read_pod(in, step_);
  read_vector(in, p_.x);
  read_vector(in, p_.v);
  read_vector(in, p_.w);
  read_vector(in, p_.f);
  read_vector(in, p_.torque);
  read_vector(in, p_.peculiar_displacement);
  std::vector<double> radius, mass;
  std::vector<std::uint32_t> id;
  read_vector(in, radius);
  read_vector(in, mass);
  read_vector(in, id);
  const std::size_t n = radius.size();
  auto x = p_.x, v = p_.v, w = p_.w, f = p_.f, t = p_.torque, d = p_.peculiar_displacement;
  p_.resize(n);
  p_.x = x, p_.v = v, p_.w = w, p_.f = f, p_.torque = t, p_.peculiar_displacement = d;
  for (std::size_t i = 0; i < n; ++i) p_.set_sphere(i, radius[i], mass[i]);
  p_.id = id;
  sorting_ = scene_.run.sort;
  note_uniform_spheres();
  read_pod(in, box_.L);
  read_pod(in, box_.offset);
  read_pod(in, box_.gamma_dot);
  read_pod(in, box_.offset_z);
  double angle = 0.0;
  read_pod(in, angle);
  box_.set_angle(angle);
  read_vector(in, nl_.first);
  read_vector(in, nl_.second);
  read_pod(in, nl_.builds);
  double r_list = 0, skin = 0;
  read_pod(in, r_list);
  read_pod(in, skin);
  nl_.set_list_radius(r_list);
  nl_.set_skin(skin);
  shell_.release();  // its slots are those of the state being replaced
  store_.read(in);
  read_pod(in, strain_since_build_);
  read_pod(in, strain_);
  live_ages_.read(in);
  lifetimes_.read(in);
  for (double* v : {&work_, &dissipated_, &energy0_, &power_prev_, &stored_, &ctx_.sums.virial_yx, &ctx_.sums.virial_yz}) read_pod(in, *v);
  std::uint64_t nrows = 0;
  read_pod(in, nrows);
  rows_.assign(nrows, {});
  for (auto& r : rows_) read_vector(in, r);
  if (prepared()) {
    for (double* v : {&prep_.start_box, &prep_.target_box, &prep_.mixing_rms_displacement, &prep_.rest_energy,
                      &prep_.wall_seconds, &prep_.z_at_rest, &prep_.p_at_rest})
      read_pod(in, *v);
    long at_rest = 0;
    for (long* v : {&prep_.mixing_steps, &prep_.compression_steps, &prep_.relaxation_steps, &at_rest}) read_pod(in, *v);
    prep_.at_rest = at_rest != 0;
  }
  // The shell is not in the checkpoint: any valid shell gives the same forces.
  refresh_shell();
}

}  // namespace grainflow::dem

// Preparation protocols (Preparation/Protocol = unjammed | jammed): a packing at rest at the
// target volume fraction, made the way jammed and unjammed packings are made in the
// literature, so that a shear start-up begins from a known structure instead of a lattice.
//
//   1. gas: the FCC lattice at Start volume fraction with random velocities, held at a fixed
//      temperature (elastic energy lost in the dashpots is put back) until the lattice has
//      melted; always frictionless, since only the positions matter;
//   2. compression: the box and the positions are scaled isotropically to the target box
//      over Compression time, with the velocities halved once per contact time so that the
//      packing stays cold and ends at rest; frictionless (unjammed) or with the scene's law
//      (jammed: frictional spheres lock into a network below random close packing);
//   3. relaxation at the target box by quenched dynamics (below) until the packing is still
//      and in force balance (or Relaxation time has passed).
// Then the scene's law takes over with tangential springs at zero, time and contact ages
// restart at 0, and the velocities are set as for the lattice start.
#include <chrono>
#include <cmath>

#include "dem/initial_state.h"
#include "dem/scene.h"
#include "dem/simulation.h"

namespace grainflow::dem {

namespace {
// Gas temperature: rms velocity per component 0.05 d / t_c. A head-on collision then
// overlaps by about 2 % of a diameter (delta ~ v t_c / pi), harmless, while a grain crosses
// its own diameter in 20 t_c, so the default mixing time moves grains by several diameters.
constexpr double kGasSpeed = 0.05;

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void Simulation::preparation_forces(const contact::ContactLaw& law, bool measure) {
  for (auto& f : p_.f) f.setZero();
  for (auto& t : p_.torque) t.setZero();
  // Contacts made and lost while preparing are not part of any age statistic.
  ctx_.time = 0.0;
  ctx_.measure = measure;
  ctx_.energy = false;
  ctx_.live_ages = nullptr;
  ctx_.lifetimes = nullptr;
  ctx_.touching = nullptr;
  ctx_.sums.clear();
  ctx_.visit = contact::whole_list(nl_, store_);  // the shell follows the shearing only
  law.compute(ctx_);
}

void Simulation::preparation_step(const contact::ContactLaw& law, bool rotations, double new_box) {
  // Velocity Verlet with no shear; the positions follow the box affinely (x -> s x), the
  // velocities do not, so the compression itself does not feed the dashpots.
  const double s = new_box / box_.L.x();
  const double h = 0.5 * dt_;
  double max_d2 = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.v[i] += (h * p_.inv_mass[i]) * p_.f[i];
    p_.peculiar_displacement[i] += dt_ * p_.v[i];
    max_d2 = std::max(max_d2, p_.peculiar_displacement[i].squaredNorm());
    p_.x[i] = s * (p_.x[i] + dt_ * p_.v[i]);
  }
  box_.L = Vec3(new_box, new_box, new_box);
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.v[i]);
  if (rotations)
    for (std::size_t i = 0; i < p_.size(); ++i) p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
  // Pairs approach affinely by (1 - s) of their distance: the same bound as a shear strain.
  strain_since_build_ += std::abs(1 - s);
  if (nl_.needs_rebuild(std::sqrt(max_d2), strain_since_build_)) rebuild_neighbours();
  preparation_forces(law);
  for (std::size_t i = 0; i < p_.size(); ++i) p_.v[i] += (h * p_.inv_mass[i]) * p_.f[i];
  if (rotations)
    for (std::size_t i = 0; i < p_.size(); ++i) p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
  double check = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) check += p_.x[i].x() + p_.v[i].x();
  if (!std::isfinite(check)) check_finite();
}

void Simulation::prepare(double gamma_dot0) {
  const double w0 = seconds_now();
  const auto& q = scene_.preparation;
  prep_ = PreparationReport{};
  // The loose start: the lattice start of the same scene at the start volume fraction (same
  // radii, since they are drawn first from the same seed).
  SceneConfig loose = scene_;
  loose.particles.volume_fraction = q.start_volume_fraction;
  const InitialState st = make_initial_state(loose, 0.0, p_, box_);
  double vol = 0.0;
  for (double a : p_.radius) vol += 4.0 / 3.0 * M_PI * a * a * a;
  const double target = std::cbrt(vol / scene_.particles.volume_fraction);
  prep_.start_box = st.lattice_box;
  prep_.target_box = target;
  note_uniform_spheres();
  step_ = 0;
  box_.gamma_dot = 0.0;
  box_.offset = 0.0;

  ContactConfig frictionless = scene_.contact;
  frictionless.friction = 0.0;
  auto smooth = contact::make_law(contact_values(frictionless));
  contact::LawSetup setup;
  setup.reference_reduced_mass = 0.5 * scene_.particles.mass;
  setup.time_step = dt_;
  smooth->setup(setup);
  const contact::ContactLaw& compression_law = q.protocol == "jammed" ? *law_ : *smooth;
  const bool compression_rotations = q.protocol == "jammed" && rotations_;

  const double d = 2 * scene_.particles.radius;
  const long per_contact = std::max(1L, long(std::llround(t_c_ / dt_)));
  auto steps_of = [&](double in_contact_times) { return long(std::llround(in_contact_times * t_c_ / dt_)); };

  // 1. Gas at the start volume fraction.
  Random rng(scene_.run.seed * 104729ULL + 31);
  const double v_gas = kGasSpeed * d / t_c_;
  set_velocities(p_, box_, v_gas, rng);
  double ek_gas = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) ek_gas += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
  std::vector<Vec3> travelled(p_.size(), Vec3::Zero());
  rebuild_neighbours();
  preparation_forces(*smooth);
  prep_.mixing_steps = steps_of(q.mixing_time);
  for (long k = 1; k <= prep_.mixing_steps; ++k) {
    preparation_step(*smooth, false, box_.L.x());
    for (std::size_t i = 0; i < p_.size(); ++i) travelled[i] += dt_ * p_.v[i];
    if (k % per_contact == 0) {
      double ek = 0.0;
      for (std::size_t i = 0; i < p_.size(); ++i) ek += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
      if (ek > 0) {
        const double f = std::sqrt(ek_gas / ek);
        for (auto& v : p_.v) v *= f;
      }
    }
  }
  double msd = 0.0;
  for (const auto& t : travelled) msd += t.squaredNorm();
  prep_.mixing_rms_displacement = std::sqrt(msd / double(p_.size())) / d;

  // 2. Compression, geometric in the box edge and ending exactly on the target box, cooled
  // by halving the velocities once per contact time. The frictional compression starts its
  // tangential springs from zero.
  for (auto& h : store_.history) h.xi[0] = h.xi[1] = h.xi[2] = 0.0;
  for (auto& w : p_.w) w.setZero();
  preparation_forces(compression_law);
  const double L0 = box_.L.x();
  prep_.compression_steps = std::max(1L, steps_of(q.compression_time));
  const long n_c = prep_.compression_steps;
  auto cool = [&](bool rotations) {
    for (auto& v : p_.v) v *= 0.5;
    if (rotations)
      for (auto& w : p_.w) w *= 0.5;
  };
  for (long k = 1; k <= n_c; ++k) {
    const double L = k == n_c ? target : L0 * std::pow(target / L0, double(k) / double(n_c));
    preparation_step(compression_law, compression_rotations, L);
    if (k % per_contact == 0) cool(compression_rotations);
  }
  const double threshold = q.kinetic_energy_threshold * scene_.contact.normal_stiffness * d * d;
  const long n_r = steps_of(q.relaxation_time);
  // Relaxation by quenched dynamics: free motion, all velocities zeroed whenever the power of
  // the forces turns negative (the packing starts to climb out of its energy valley). Unlike
  // the cooling above, this does not overdamp the soft collective modes, so below jamming
  // the overlaps open instead of creeping towards zero and the contacts are lost.
  auto rest_energy = [&]() {
    // Kinetic energy plus what the unbalanced force (and torque) would give in one t_c:
    // small only when the packing is both still and in force balance.
    double e = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      e += 0.5 * p_.mass[i] * p_.v[i].squaredNorm() + 0.5 * t_c_ * t_c_ * p_.inv_mass[i] * p_.f[i].squaredNorm();
      if (compression_rotations)
        e += 0.5 / p_.inv_inertia[i] * p_.w[i].squaredNorm() + 0.5 * t_c_ * t_c_ * p_.inv_inertia[i] * p_.torque[i].squaredNorm();
    }
    return e / double(p_.size());
  };
  prep_.rest_energy = rest_energy();
  prep_.at_rest = prep_.rest_energy < threshold;
  for (long k = 1; k <= n_r && !prep_.at_rest; ++k) {
    preparation_step(compression_law, compression_rotations, target);
    ++prep_.relaxation_steps;
    double power = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) power += p_.f[i].dot(p_.v[i]);
    if (compression_rotations)
      for (std::size_t i = 0; i < p_.size(); ++i) power += p_.torque[i].dot(p_.w[i]);
    if (power < 0) {
      for (auto& v : p_.v) v.setZero();
      for (auto& w : p_.w) w.setZero();
    }
    if (k % per_contact == 0) {
      prep_.rest_energy = rest_energy();
      prep_.at_rest = prep_.rest_energy < threshold;
    }
  }
  if (!prep_.at_rest) prep_.rest_energy = rest_energy();

  // The packing at rest, through the scene's law with zero velocities (no dashpot forces):
  // what the fluctuation added at t = 0 does not hide.
  for (auto& v : p_.v) v.setZero();
  for (auto& w : p_.w) w.setZero();
  if (q.protocol == "unjammed")
    for (auto& h : store_.history) h.xi[0] = h.xi[1] = h.xi[2] = 0.0;
  preparation_forces(*law_, true);
  {
    const auto& S = ctx_.sums;
    prep_.z_at_rest = 2.0 * double(S.contacts) / double(p_.size());
    prep_.p_at_rest = (S.virial[0] + S.virial[4] + S.virial[8]) / (3 * box_.volume());
  }

  // The shear starts here: the scene's law, time, strain and contact ages at 0, velocities =
  // streaming profile + fluctuation as after the lattice compression. The unjammed packing
  // gets its friction now, with tangential springs at zero; the jammed one keeps the
  // tangential forces that hold it in balance.
  box_.L = Vec3(target, target, target);
  for (auto& h : store_.history) h.t_created = 0.0;
  step_ = 0;
  strain_ = 0.0;
  box_.offset = 0.0;
  Random vel_rng(scene_.run.seed * 7919ULL + 17);
  box_.gamma_dot = gamma_dot0;
  set_velocities(p_, box_, initial_fluctuation(scene_), vel_rng);
  prep_.wall_seconds = seconds_now() - w0;
}

}  // namespace grainflow::dem

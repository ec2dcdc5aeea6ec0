// The mapping of a DEM scene onto LAMMPS commands (docs/lammps.md). The reference for the
// physics of the mapping is benchmarks/dem_vs_lammps.in, the same seed-003 case run side by
// side: parallel law -> pair gran/hooke/history, Lees-Edwards -> triclinic fix deform ...
// remap v, the skin in mean diameters -> neighbor in length units.
#include "dem/lammps/script.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "dem/protocols.h"
#include "dem/scene.h"

namespace grainflow::dem::lammps {

namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// zeta = -ln e / sqrt(pi^2 + ln^2 e), the damping ratio of the parallel law (docs/dem.md).
double damping_ratio(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}
}  // namespace

bool available() {
#ifdef GRAINFLOW_HAVE_LAMMPS
  return true;
#else
  return false;
#endif
}

void check_supported(const SceneConfig& s) {
  const std::string why = " (Run/Engine = lammps; docs/lammps.md)";
  if (s.contact.law != "parallel")
    throw InputError("Contact/Law = " + s.contact.law +
                     " cannot run in LAMMPS: its granular pair styles have no Maxwell (serial spring-dashpot) "
                     "normal law whose force returns through zero before the surfaces part; use Run/Engine = grainflow" +
                     why);
  if (s.particles.polydispersity > 0)
    throw InputError("Particles/Polydispersity = " + num(s.particles.polydispersity) +
                     " cannot run in LAMMPS: pair gran/hooke/history has one gamma_n for all pairs (force c = m_eff "
                     "gamma_n), the parallel law's dashpot 2 zeta sqrt(K_n m_red) scales with sqrt(m_red), so only "
                     "monodisperse packings have the same restitution in both" +
                     why);
  static const std::set<std::string> piecewise = {"steady", "reversal", "cessation", "rate_step"};
  if (!piecewise.count(s.shear.protocol))
    throw InputError("Shear/Protocol = " + s.shear.protocol +
                     " cannot run in LAMMPS: the LAMMPS engine imposes piecewise-constant rates in the x-y plane "
                     "(steady | reversal | cessation | rate_step) through fix deform xy erate; a rate that changes "
                     "at every step, or a shear direction that turns, has no homogeneous switch there" +
                     why);
  if (s.preparation.protocol == "jammed" && s.contact.friction > 0)
    throw InputError("Preparation/Protocol = jammed cannot run in LAMMPS: the jammed packing is held by its tangential "
                     "springs, and the contact history of pair gran/hooke/history cannot be set from outside (the packing "
                     "would start with the springs at zero); use unjammed or lattice" +
                     why);
  if (s.run.checkpoint_interval > 0)
    throw InputError("Run/Checkpoint interval = " + num(s.run.checkpoint_interval) +
                     ": a LAMMPS run writes no checkpoint.bin to resume from (use LAMMPS restart files and "
                     "`grainflow dem import lammps` for branches)" +
                     why);
  for (const auto& st : s.run.statistics)
    if (st == "groups" || st == "energy" || st == "ages") {
      const std::string reason =
          st == "groups" ? "the contact graph is not kept across the MPI ranks"
          : st == "energy"
              ? "the dissipation of the pair style is not reported"
              : "pair gran/hooke/history keeps no contact age, and the atom ids of compute property/local do not "
                "line up with the forces of compute pair/local (LAMMPS 2022: other orders, and other pair sets "
                "between runs); ages of LAMMPS runs come from dump snapshots through `grainflow dem import lammps`";
      throw InputError("Run/Statistics = " + st + " is not available from the LAMMPS engine: " + reason +
                       "; measure it with Run/Engine = grainflow" + why);
    }
}

double normal_damping(const SceneConfig& s) {
  const double m_red = 0.5 * s.particles.mass;
  return 2 * damping_ratio(s.contact.restitution) * std::sqrt(s.contact.normal_stiffness / m_red);
}

std::string data_file(const StartState& st) {
  std::ostringstream o;
  o.precision(17);
  o << "LAMMPS data file of a grainflow scene (atom_style sphere)\n\n"
    << st.x.size() << " atoms\n1 atom types\n\n"
    << "0 " << st.box[0] << " xlo xhi\n0 " << st.box[1] << " ylo yhi\n0 " << st.box[2] << " zlo zhi\n"
    << "0 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < st.x.size(); ++i) {
    const double a = st.radius[i];
    const double density = st.mass[i] / (4.0 / 3.0 * M_PI * a * a * a);
    o << i + 1 << " 1 " << 2 * a << ' ' << density << ' ' << st.x[i][0] << ' ' << st.x[i][1] << ' ' << st.x[i][2]
      << "\n";
  }
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < st.x.size(); ++i)
    o << i + 1 << ' ' << st.v[i][0] << ' ' << st.v[i][1] << ' ' << st.v[i][2] << ' ' << st.w[i][0] << ' ' << st.w[i][1]
      << ' ' << st.w[i][2] << "\n";
  return o.str();
}

std::vector<std::string> setup_commands(const SceneConfig& s, const std::string& data_path, double gamma_dot) {
  const auto& c = s.contact;
  const double d = 2 * s.particles.radius;
  std::vector<std::string> cmd = {
      "units lj",
      "atom_style sphere",
      "dimension 3",
      "boundary p p p",
      // newton off: each contact is computed once per rank pair and reported once by pair/local.
      "newton off",
      // Ghost atoms carry velocities: the dashpot and the remapped velocities across y need them.
      "comm_modify vel yes",
      "read_data " + data_path,
      // K_n, K_t, gamma_n, gamma_t = 0 (no tangential dashpot), mu, dampflag 0.
      "pair_style gran/hooke/history " + num(c.normal_stiffness) + " " + num(c.tangential_ratio * c.normal_stiffness) +
          " " + num(normal_damping(s)) + " 0 " + num(c.friction) + " 0",
      "pair_coeff * *",
      // Run/Skin is in mean diameters.
      "neighbor " + num(s.run.skin * d) + " bin",
      "neigh_modify delay 0 every 1 check yes",
      "timestep " + num(time_step(s)),
      "fix gf_nve all nve/sphere",
      // Per contact: |r_ij|, the signed normal force F_n (force = F_n, f_x = x_ij F_n / |r_ij|
      // ...) and the tangential force (p1..p3).
      std::string("compute ") + kContactCompute + " all pair/local dist force fx fy fz p1 p2 p3",
      "thermo 0",
  };
  cmd.push_back(deform_command(gamma_dot));
  return cmd;
}

std::string deform_command(double gamma_dot) {
  // Lees-Edwards as a tilting box: the image at y + L_y moves with gamma_dot L_y in x; remap v
  // gives a grain that crosses y its image's velocity; flip keeps the tilt within half a box.
  return "fix gf_shear all deform 1 xy erate " + num(gamma_dot) + " remap v flip yes";
}

std::vector<std::string> shear_rate_commands(double gamma_dot) { return {"unfix gf_shear", deform_command(gamma_dot)}; }

std::string velocity_shift_command(double dg, double y_lo, double l_y) {
  return "velocity all ramp vx " + num(-0.5 * dg * l_y) + " " + num(0.5 * dg * l_y) + " y " + num(y_lo) + " " +
         num(y_lo + l_y) + " sum yes units box";
}

Schedule::Schedule(const SceneConfig& scene, double dt, long check_every) : check_every_(check_every) {
  total_ = long(std::llround(scene.shear.end_time / dt));
  sample_every_ = std::max(1L, long(std::llround(scene.run.sample_interval / dt)));
  const auto protocol = make_protocol(shear_values(scene.shear));
  // The rate of step k is the protocol's at t = k dt (dem/simulation.cc); the pieces are
  // found by scanning, so any piecewise-constant protocol maps.
  rates_.push_back({0, protocol->shear_rate(0.0)});
  for (long k = 1; k < total_; ++k) {
    const double g = protocol->shear_rate(double(k) * dt);
    if (g != rates_.back().second) {
      rates_.push_back({k, g});
      switches_.push_back(k);
      if (switches_.size() > 1000)
        throw InputError("Shear/Protocol = " + scene.shear.protocol +
                         ": more than 1000 rate changes; the LAMMPS engine maps piecewise-constant rates only");
    }
  }
}

double Schedule::rate(long k) const {
  auto it = std::upper_bound(rates_.begin(), rates_.end(), k,
                             [](long s, const std::pair<long, double>& p) { return s < p.first; });
  return std::prev(it)->second;
}

long Schedule::next_stop(long step) const {
  long next = std::min(total_, (step / sample_every_ + 1) * sample_every_);
  if (check_every_ > 0) next = std::min(next, (step / check_every_ + 1) * check_every_);
  const auto it = std::upper_bound(switches_.begin(), switches_.end(), step);
  if (it != switches_.end()) next = std::min(next, *it);
  return next;
}

}  // namespace grainflow::dem::lammps

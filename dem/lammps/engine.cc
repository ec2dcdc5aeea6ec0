// Run/Engine = lammps (docs/lammps.md). The start state is the embedded engine's (lattice or
// unjammed preparation, made on rank 0 and handed over as a data file), the dynamics are
// LAMMPS's, and every measurement is reduced over the ranks here from LAMMPS's per-contact
// and per-atom data, with the conventions of docs/dem.md.
#define LAMMPS_LIB_MPI 1
#include "dem/lammps/engine.h"

#include <mpi.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "library.h"

#include "common/io.h"
#include "dem/contact/law.h"
#include "dem/lammps/run_folder.h"
#include "dem/lammps/script.h"
#include "dem/protocols.h"
#include "dem/scene.h"
#include "dem/simulation.h"

namespace grainflow::dem::lammps {

namespace {

/// MPI for the process: initialised here if the caller has not (a serial `grainflow dem`),
/// finalised at exit then.
struct MpiSession {
  bool owned = false;
  MpiSession() {
    int done = 0;
    MPI_Initialized(&done);
    if (!done) {
      MPI_Init(nullptr, nullptr);
      owned = true;
    }
  }
  ~MpiSession() {
    int done = 0;
    MPI_Finalized(&done);
    if (owned && !done) MPI_Finalize();
  }
};

int mpi_rank() {
  static MpiSession session;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

/// One LAMMPS instance on MPI_COMM_WORLD; every command is kept for DIR/lammps/in.lammps.
class Instance {
 public:
  explicit Instance(const std::string& log_path) {
    std::vector<std::string> args = {"grainflow", "-screen", "none", "-log", log_path, "-nocite"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    handle_ = lammps_open(int(argv.size()), argv.data(), MPI_COMM_WORLD, nullptr);
    if (!handle_) throw std::runtime_error("LAMMPS: lammps_open failed");
  }
  ~Instance() { lammps_close(handle_); }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  void command(const std::string& c) {
    log_ += c + "\n";
    lammps_command(handle_, c.c_str());
    if (lammps_has_error(handle_)) {
      char buf[2048] = {0};
      lammps_get_last_error_message(handle_, buf, sizeof buf);
      throw std::runtime_error(std::string("LAMMPS: ") + buf + " (command: " + c + ")");
    }
  }
  void comment(const std::string& c) { log_ += "# " + c + "\n"; }
  void* handle() const { return handle_; }
  const std::string& log() const { return log_; }

 private:
  void* handle_ = nullptr;
  std::string log_;
};

struct Box {
  double lo[3], hi[3], xy, yz, xz;
  double length(int a) const { return hi[a] - lo[a]; }
  double volume() const { return length(0) * length(1) * length(2); }
};

Box box_of(void* h) {
  Box b{};
  int periodic[3], changes = 0;
  lammps_extract_box(h, b.lo, b.hi, &b.xy, &b.yz, &b.xz, periodic, &changes);
  return b;
}

/// What one sample needs, summed over the ranks: contacts, the virial sum r_a f_b (9), the
/// fabric sum n_a n_b (6), the kinetic sum m c_a c_b of the peculiar velocities (6).
struct Sums {
  double contacts = 0, w[9] = {0}, fabric[6] = {0}, k[6] = {0};
};

/// This rank's part of the sums.
Sums local_sums(void* h, double gamma_dot) {
  Sums s;
  const int rows = *static_cast<int*>(lammps_extract_compute(h, kContactCompute, LMP_STYLE_LOCAL, LMP_SIZE_ROWS));
  double** c = rows > 0 ? static_cast<double**>(lammps_extract_compute(h, kContactCompute, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY))
                        : nullptr;
  for (int r = 0; r < rows; ++r) {
    const double* q = c[r];  // dist, F_n, F_n x_ij/|r_ij| (3), tangential force (3)
    const double dist = q[0], fn = q[1];
    // pair/local lists every pair within the cutoff: pairs that do not touch have no force.
    if (fn == 0.0 && q[5] == 0.0 && q[6] == 0.0 && q[7] == 0.0) continue;
    s.contacts += 1;
    if (fn == 0.0) continue;  // touching with exactly zero normal force: no direction given
    const double r_ij[3] = {q[2] * dist / fn, q[3] * dist / fn, q[4] * dist / fn};
    const double f[3] = {q[2] + q[5], q[3] + q[6], q[4] + q[7]};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.w[3 * a + b] += r_ij[a] * f[b];
    const double n[3] = {r_ij[0] / dist, r_ij[1] / dist, r_ij[2] / dist};
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int m = 0; m < 6; ++m) s.fabric[m] += n[ab[m][0]] * n[ab[m][1]];
  }
  // Kinetic part from the peculiar velocities c = v - gamma_dot (y - y_lo - L_y/2) e_x.
  const Box b = box_of(h);
  const double y0 = b.lo[1] + 0.5 * b.length(1);
  const int nlocal = lammps_extract_setting(h, "nlocal");
  double** x = static_cast<double**>(lammps_extract_atom(h, "x"));
  double** v = static_cast<double**>(lammps_extract_atom(h, "v"));
  double* m = static_cast<double*>(lammps_extract_atom(h, "rmass"));
  for (int i = 0; i < nlocal; ++i) {
    const double cv[3] = {v[i][0] - gamma_dot * (x[i][1] - y0), v[i][1], v[i][2]};
    s.k[0] += m[i] * cv[0] * cv[0];
    s.k[1] += m[i] * cv[1] * cv[1];
    s.k[2] += m[i] * cv[2] * cv[2];
    s.k[3] += m[i] * cv[0] * cv[1];
    s.k[4] += m[i] * cv[0] * cv[2];
    s.k[5] += m[i] * cv[1] * cv[2];
  }
  return s;
}

Sums reduce(const Sums& local) {
  Sums g;
  MPI_Allreduce(&local, &g, int(sizeof(Sums) / sizeof(double)), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return g;
}

std::vector<double> make_row(const Sums& s, double t, double gamma_dot, double strain, double volume, long n,
                             bool pressure, bool fabric) {
  const double V = volume;
  const double* w = s.w;
  double k[6];
  for (int a = 0; a < 6; ++a) k[a] = -s.k[a] / V;
  auto sym = [&](int a, int b) { return -0.5 * (w[3 * a + b] + w[3 * b + a]) / V; };
  std::vector<double> row = {t,        gamma_dot, -w[0] / V, -w[4] / V, -w[8] / V, sym(0, 1), sym(0, 2), sym(1, 2),
                             k[0],     k[1],      k[2],      k[3],      k[4],      k[5],      2.0 * s.contacts / double(n),
                             strain,   -0.5 * (w[1] - w[3]) / V};
  if (pressure) {
    const double pc = (w[0] + w[4] + w[8]) / (3 * V), pk = -(k[0] + k[1] + k[2]) / 3;
    row.insert(row.end(), {pc + pk, pc, pk});
  }
  if (fabric) {
    double A[6] = {0, 0, 0, 0, 0, 0};
    if (s.contacts > 0)
      for (int a = 0; a < 6; ++a) A[a] = s.fabric[a] / s.contacts;
    const auto inv = fabric_invariants(A);
    row.insert(row.end(), {A[0], A[1], A[2], A[3], A[4], A[5], inv[0], inv[1]});
  }
  return row;
}

/// Shifts every local atom's v_x by dg (y - y_lo - L_y/2): the homogeneous switch of the
/// embedded engine (docs/dem.md); ghosts get the new velocities at the next run's setup.
void shift_velocities(void* h, double dg) {
  const Box b = box_of(h);
  const double y0 = b.lo[1] + 0.5 * b.length(1);
  const int nlocal = lammps_extract_setting(h, "nlocal");
  double** x = static_cast<double**>(lammps_extract_atom(h, "x"));
  double** v = static_cast<double**>(lammps_extract_atom(h, "v"));
  for (int i = 0; i < nlocal; ++i) v[i][0] += dg * (x[i][1] - y0);
}

}  // namespace

RunResult run(const SceneConfig& scene, const std::string& out_dir, const RunOptions& options) {
  check_supported(scene);
  const int rank = mpi_rank();
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const bool root = rank == 0;
  const std::string lmp_dir = out_dir + "/lammps";

  // Start state, law and the record's constants from the embedded engine, on rank 0.
  RunRecord rec;
  rec.scene = scene;
  const double dt = time_step(scene);
  const double t_c = shortest_contact_time(scene);
  const auto protocol = make_protocol(shear_values(scene.shear));
  rec.switch_time = protocol->switch_time();
  std::tie(rec.average_start, rec.average_end) = steady_window(scene, rec.switch_time);
  rec.time_step = dt;
  rec.contact_time = t_c;
  rec.columns = stress_columns(scene.run);
  if (root) {
    make_directories(lmp_dir);
    Simulation sim(scene);
    sim.initialise();
    StartState st;
    const auto& p = sim.particles();
    st.box = {sim.box().L.x(), sim.box().L.y(), sim.box().L.z()};
    for (std::size_t i = 0; i < p.size(); ++i) {
      st.x.push_back({p.x[i].x(), p.x[i].y(), p.x[i].z()});
      st.v.push_back({p.v[i].x(), p.v[i].y(), p.v[i].z()});
      st.w.push_back({p.w[i].x(), p.w[i].y(), p.w[i].z()});
    }
    st.radius = p.radius;
    st.mass = p.mass;
    write_file_atomic(lmp_dir + "/start.data", data_file(st));
    rec.box = st.box;
    rec.law_name = sim.law().name();
    rec.law_parameters = sim.law().parameters();
    rec.tau_f = sim.law().tau_f();
    if (sim.prepared()) {
      const auto& r0 = sim.rows().front();
      const auto& rep = sim.preparation();
      rec.preparation = {{"protocol", scene.preparation.protocol},
                         {"Z0_embedded_engine", r0[14]},
                         {"Z_at_rest", rep.z_at_rest},
                         {"p_at_rest", rep.p_at_rest},
                         {"at_rest", rep.at_rest},
                         {"start_volume_fraction", scene.preparation.start_volume_fraction},
                         {"note", "prepared by the embedded engine (docs/dem.md), then run in LAMMPS"}};
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);

  Instance lmp(lmp_dir + "/log.lammps");
  void* h = lmp.handle();
  const Schedule plan(scene, dt, 0);
  double g = plan.rate(0);
  for (const auto& c : setup_commands(scene, lmp_dir + "/start.data", g)) lmp.command(c);
  lmp.command("run 0 post no");

  const bool pressure = wants(scene.run, "pressure"), fabric = wants(scene.run, "fabric");
  const long n = long(std::llround(lammps_get_natoms(h)));
  double strain = 0.0;
  auto measure = [&](long step) {
    const Sums s = reduce(local_sums(h, g));
    if (plan.is_sample(step) && root)
      rec.rows.push_back(make_row(s, double(step) * dt, g, strain, box_of(h).volume(), n, pressure, fabric));
  };
  measure(0);

  Progress progress("dem lammps " + scene.shear.protocol, double(plan.total_steps()), options.progress && root);
  const double w0 = wall_seconds();
  long step = 0;
  while (step < plan.total_steps()) {
    const double g_next = plan.rate(step);
    if (g_next != g) {
      const Box b = box_of(h);
      lmp.comment("rate switch at step " + std::to_string(step) + ": v_x += dgamma_dot (y - y_lo - L_y/2), in place; as a command:");
      lmp.comment(velocity_shift_command(g_next - g, b.lo[1], b.length(1)));
      shift_velocities(h, g_next - g);
      for (const auto& c : shear_rate_commands(g_next)) lmp.command(c);
      g = g_next;
    }
    const long next = plan.next_stop(step);
    lmp.command("run " + std::to_string(next - step) + " post no");
    strain += g * double(next - step) * dt;
    step = next;
    measure(step);
    if (options.stop_after_steps >= 0 && step >= options.stop_after_steps) break;
    progress.update(double(step));
  }
  progress.finish();

  RunResult res;
  res.particles = n;
  res.time_step = dt;
  res.steps = step;
  res.wall_seconds = wall_seconds() - w0;
  res.us_per_particle_step = step > 0 ? 1e6 * res.wall_seconds / (double(step) * double(n)) : 0.0;
  res.completed = step >= plan.total_steps();
  if (root) {
    write_file_atomic(lmp_dir + "/in.lammps", lmp.log());
    rec.performance = {{"engine", "lammps"},
                       {"lammps_version", lammps_version(h)},
                       {"mpi_ranks", ranks},
                       {"steps", res.steps},
                       {"particles", n},
                       {"wall_seconds", res.wall_seconds},
                       {"us_per_particle_step", res.us_per_particle_step},
                       {"input", "lammps/in.lammps"}};
    if (res.completed) {
      write_run_folder(rec, out_dir);
      std::ifstream in(out_dir + "/summary.json");
      std::stringstream ss;
      ss << in.rdbuf();
      res.summary_json = ss.str();
    }
  }
  return res;
}

}  // namespace grainflow::dem::lammps

// A contact law as the engine sees it: chosen by name (`Contact/Law`) from a registry,
// set up once per scene, then asked to evaluate all pair forces. The virtual call is per
// force evaluation; inside, the law runs the templated pair loop (force_loop.h) composed
// from its normal and tangential parts, so the inner loop has no virtual calls.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/registry.h"
#include "dem/contact_store.h"
#include "dem/lees_edwards_box.h"
#include "dem/neighbour.h"
#include "dem/particles.h"

namespace grainflow::dem {

class AgeStatistics;

namespace contact {

/// What one force evaluation accumulates besides the forces.
struct PairSums {
  double virial[9] = {0};  // sum r_ij (x) f_ij over contacts, row-major
  double fabric[6] = {0};  // sum n (x) n: xx yy zz xy xz yz
  long contacts = 0;
  double stored_energy = 0.0;      // energy mode
  double dissipated_energy = 0.0;  // energy mode: during this step
  double virial_yx = 0.0;          // energy mode: sum r_y f_x (shear power)
  double virial_yz = 0.0;          // energy mode: sum r_y f_z (shear power of a rotated direction)
  void clear() { *this = PairSums{}; }
  void add(const PairSums& o) {
    for (int a = 0; a < 9; ++a) virial[a] += o.virial[a];
    for (int a = 0; a < 6; ++a) fabric[a] += o.fabric[a];
    contacts += o.contacts;
    stored_energy += o.stored_energy;
    dissipated_energy += o.dissipated_energy;
    virial_yx += o.virial_yx;
    virial_yz += o.virial_yz;
  }
};

/// What one thread of the pair loop accumulates privately: forces and torques (threads
/// after the first; the first writes into the particles), sums, and the age events in pair
/// order, so that the reduction in thread order gives the same bytes for a thread count.
struct PairScratch {
  std::vector<Vec3> f, torque;
  PairSums sums;
  std::vector<std::uint32_t> touching;
  std::vector<std::pair<double, double>> live;  // age, normal force
  std::vector<double> ended;                    // lifetimes
  double epilogue_value = 0.0;
};

struct ForceContext {
  Particles* particles = nullptr;
  const LeesEdwardsBox* box = nullptr;
  /// The pairs to visit and their contact slots, in list order: the whole list and its
  /// store (whole_list), or the contact shell's copy, which holds every pair in contact or
  /// active (docs/dem.md). The other pairs of the list would be skipped by the loop anyway,
  /// so the forces are the same bit for bit.
  PairSet visit;
  double time = 0.0;  // time of the positions
  double dt = 0.0;
  double uniform_reduced_mass = 0.0;  // > 0: every pair has this reduced mass
  bool measure = false;  // fill virial/fabric/contacts, live ages, touching
  bool energy = false;   // fill the energy terms
  AgeStatistics* live_ages = nullptr;   // with measure: record live contacts' ages and forces
  AgeStatistics* lifetimes = nullptr;   // record lifetimes of contacts that end
  std::vector<std::uint32_t>* touching = nullptr;  // with measure: pair indices in contact
  int threads = 1;  // threads of the pair loop (dem/threads.h)
  /// Per-particle work that needs only the particle's own complete force (the second
  /// half-kick of the step): run by each thread on its part of the particles inside the
  /// loop's parallel region, which saves the step one more region (docs/dem.md, "Threads").
  /// The values it returns are summed in thread order into epilogue_sum.
  using Epilogue = double (*)(void* data, std::size_t begin, std::size_t end);
  Epilogue epilogue = nullptr;
  void* epilogue_data = nullptr;
  double epilogue_sum = 0.0;
  PairSums sums;
  std::vector<PairScratch> scratch;  // one per thread, kept between evaluations
};

/// Every pair of `list` with its slots in `store` (which must have one per pair).
inline PairSet whole_list(const NeighbourList& list, ContactStore& store) {
  return {list.first.data(), list.second.data(), store.active.data(), store.history.data(), nullptr, list.size()};
}

/// Dimensions every law needs at set-up.
struct LawSetup {
  double reference_reduced_mass = 0.5;  // m_red of two reference spheres
  double time_step = 0.0;
};

class ContactLaw {
 public:
  static const char* kind() { return "contact law"; }
  virtual ~ContactLaw() = default;
  virtual std::string name() const = 0;
  /// Time step and reference pair (sets dashpot constants that depend on dt).
  virtual void setup(const LawSetup& s) = 0;
  /// Binary-collision contact time of a pair with reduced mass m_red (closed form).
  virtual double contact_time(double m_red) const = 0;
  /// Force relaxation time of a contact: R/K (serial), inf (parallel).
  virtual double tau_f() const = 0;
  /// Whether contacts carry tangential force (rotations are integrated only then).
  virtual bool tangential() const = 0;
  /// Named parameters for summary.json.
  virtual std::map<std::string, double> parameters() const = 0;
  /// Adds all pair forces (and torques) to particles->f / ->torque.
  virtual void compute(ForceContext& c) const = 0;
};

using LawRegistry = Registry<ContactLaw>;

/// The law named in the Contact section values (keys of declare_scene_sections()).
std::unique_ptr<ContactLaw> make_law(const ParameterValues& contact);

}  // namespace contact
}  // namespace grainflow::dem

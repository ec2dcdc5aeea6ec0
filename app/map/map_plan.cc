#include "app/map/map_plan.h"

#include <cmath>
#include <iostream>
#include <sstream>

#include "common/io.h"

namespace grainflow::map {

SectionSpec map_section() {
  using K = PatternKind;
  return {"Map",
          {{"DEM scene", "", K::Text, 0, 0, "",
            "DEM scene the grid starts from (relative to this scene file; empty: the DEM defaults). Its Normal "
            "stiffness, Radius, Mass, Preparation and Run keys are kept; the Map keys below replace the rest"},
           {"Volume fractions", "0.48, 0.56, 0.64", K::DoubleList, 0, 1, "", "solid fractions C of the grid, increasing"},
           {"Stiffness numbers", "1e2, 1e3, 1e4, 1e5", K::DoubleList, 1e-300, 1e300, "",
            "dimensionless stiffnesses K* = K_n / (rho D^3 gamma_dot^2) of the grid, increasing; set through the shear "
            "rate at the scene's K_n"},
           {"Friction", "0.5", K::Double, 0, 1e300, "", "Coulomb friction mu of the contacts"},
           {"Restitution", "0.7", K::Double, 1e-6, 1, "", "binary-collision restitution e"},
           {"Polydispersity", "0.1", K::Double, 0, 0.5, "", "diameters uniform in D (1 +- this)"},
           {"Particles", "256", K::Integer, 2, 1e9, "", "spheres per run"},
           {"Strain", "5", K::Double, 1e-6, 1e300, "", "strain of every run; steady averages over its second half"},
           {"Sample strain", "0.02", K::Double, 1e-9, 1e300, "", "strain between stress.csv rows"},
           {"Seeds", "1", K::Integer, 1, 1000, "", "independent runs per grid point (standard errors between them)"},
           {"Jobs", "1", K::Integer, 1, 1024, "", "DEM runs at the same time (the cores left over become threads)"},
           {"Table file", "", K::Text, 0, 0, "",
            "if not empty: also write the grid's coefficient table for the `table` coefficient law (a "
            "parameters.json, relative to the output directory; docs/map.md)"},
           {"Held-out map", "", K::Text, 0, 0, "",
            "with a Table file: the map.csv of DEM states not in the table (another grainflow map's); the "
            "table's steady sigma_xy and p at each, with the standard error it inherits from the grid, against "
            "them in table_check.csv (docs/map.md)"}}};
}

namespace {

std::vector<double> increasing(const ParameterValues& map, const std::string& key) {
  const std::vector<double> v = map.reals(key);
  if (v.empty()) throw InputError("Map/" + key + ": empty (give at least one value)");
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) {
      std::ostringstream m;
      m << "Map/" << key << ": values must increase (" << v[i - 1] << " then " << v[i] << ")";
      throw InputError(m.str());
    }
  return v;
}

}  // namespace

MapPlan map_plan(const ParameterValues& map) {
  MapPlan p;
  p.volume_fractions = increasing(map, "Volume fractions");
  p.stiffness_numbers = increasing(map, "Stiffness numbers");
  // Random close packing of spheres is ~0.64; an FCC start cannot exceed 0.74.
  for (double c : p.volume_fractions)
    if (!(c > 0 && c < 0.74)) {
      std::ostringstream m;
      m << "Map/Volume fractions: " << c << " is not in (0, 0.74)";
      throw InputError(m.str());
    }
  p.friction = map.real("Friction");
  p.restitution = map.real("Restitution");
  p.polydispersity = map.real("Polydispersity");
  p.particles = map.integer("Particles");
  p.strain = map.real("Strain");
  p.sample_strain = map.real("Sample strain");
  if (p.sample_strain * 20 > p.strain) {
    std::ostringstream m;
    m << "Map/Sample strain: " << p.sample_strain << " leaves fewer than 10 rows in the steady half of Map/Strain = "
      << p.strain;
    throw InputError(m.str());
  }
  p.seeds = int(map.integer("Seeds"));
  p.jobs = int(map.integer("Jobs"));
  return p;
}

#ifdef GRAINFLOW_CALIBRATION_HAS_DEM

double shear_rate_for(const dem::SceneConfig& scene, double stiffness_number) {
  const double a = scene.particles.radius, d = 2 * a;
  const double rho = scene.particles.mass / (4.0 / 3.0 * M_PI * a * a * a);
  return std::sqrt(scene.contact.normal_stiffness / (rho * d * d * d * stiffness_number));
}

dem::SceneConfig map_scene(const dem::SceneConfig& base, const MapPlan& plan) {
  dem::SceneConfig s = base;
  s.particles.number = plan.particles;
  s.particles.polydispersity = plan.polydispersity;
  s.contact.law = "parallel";  // friction and restitution are the parallel law's keys
  s.contact.friction = plan.friction;
  s.contact.restitution = plan.restitution;
  s.shear.protocol = "steady";
  s.run.statistics = {"stress", "pressure", "groups", "ages"};
  s.run.average_start = s.run.average_end = -1;  // auto: the second half of the run
  s.run.seeds.clear();
  return s;
}

MapRow map_row(const dem::SceneConfig& scene, const MapPlan& plan, double stiffness_number) {
  MapRow r;
  r.scene = scene;
  const double g = shear_rate_for(scene, stiffness_number);
  r.scene.shear.shear_rate = g;
  r.scene.shear.end_time = plan.strain / g;
  r.scene.run.sample_interval = plan.sample_strain / g;
  r.sweep.volume_fractions = plan.volume_fractions;
  r.sweep.shear_rates = {g};
  r.sweep.protocols = {"steady"};
  r.sweep.seeds = plan.seeds;
  r.sweep.jobs = plan.jobs;
  r.sweep.end_time = r.scene.shear.end_time;
  return r;
}

std::vector<std::string> run_map(const dem::SceneConfig& base, const MapPlan& plan, const std::string& dir,
                                 bool progress) {
  const dem::SceneConfig scene = map_scene(base, plan);
  std::vector<std::string> dirs;
  // One sweep per K* row (its End time and Sample interval follow the row's shear rate).
  for (double k : plan.stiffness_numbers) {
    const MapRow row = map_row(scene, plan, k);
    if (progress) {
      std::ostringstream line;  // its own stream: run_sweep leaves std::cerr in fixed notation
      line << "map: K* = " << k << ", gamma_dot = " << row.scene.shear.shear_rate << "\n";
      std::cerr << line.str();
    }
    for (auto& d : calibration::run_sweep(row.scene, row.sweep, dir, progress)) dirs.push_back(d);
  }
  return dirs;
}

#endif

}  // namespace grainflow::map

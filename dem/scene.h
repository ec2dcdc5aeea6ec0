// The DEM scene: declaration of its sections (plain SectionSpecs), parsing of the values
// into dem::SceneConfig (api.h), checks, and derived quantities (box, time step).
#pragma once

#include <string>

#include "common/shear_history.h"
#include "dem/api.h"

namespace grainflow::dem {

/// FCC close packing pi / (3 sqrt 2): the densest start lattice.
constexpr double kFccPacking = 0.74048;
/// Random close packing of spheres: a polydisperse start beyond it cannot be compressed to.
constexpr double kRandomClosePacking = 0.64;

/// The values of the Contact / Shear sections as the registries' factories read them.
ParameterValues contact_values(const ContactConfig& c);
ParameterValues shear_values(const ShearConfig& s);
/// The Shear section as the one definition of a shear history (common/shear_history.h).
ShearHistory shear_history(const ShearConfig& s);

/// Run/Seeds: "" (none), a range "1..12" or a list "1, 4, 9"; InputError naming the key.
std::vector<unsigned long> parse_seeds(const std::string& text);

/// The statistics a scene may ask for.
const std::vector<std::string>& known_statistics();
bool wants(const RunConfig& r, const std::string& statistic);

/// Smallest and mean particle diameter and the largest one.
double min_diameter(const ParticlesConfig& p);
double max_diameter(const ParticlesConfig& p);
/// Mass of a sphere of radius a (mass scales with volume).
double mass_of(const ParticlesConfig& p, double a);

/// The shortest binary contact time over pairs (the two smallest spheres) and the time step
/// the scene runs with (auto = that t_c / 50).
double shortest_contact_time(const SceneConfig& s);
double time_step(const SceneConfig& s);

}  // namespace grainflow::dem

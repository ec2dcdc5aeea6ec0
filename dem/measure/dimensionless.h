// The dimensionless groups of a steady DEM state (docs/model.md section 3), written to
// summary.json by both engines (dem/run.cc, dem/lammps/run_folder.cc). Undefined groups (at
// rest, K* and sigma*; without pressure, the inertial number) are JSON null.
#pragma once

#include <nlohmann/json.hpp>

namespace grainflow::dem {

struct SteadyState {
  double shear_rate;        // |gamma_dot| [1/time]
  double normal_stiffness;  // K_n
  double mass, density, diameter;
  double txy, tyy, pressure;  // steady total stress
  double tau_f;               // the contact law's tau_f
};

nlohmann::json dimensionless_groups(const SteadyState& s);

}  // namespace grainflow::dem

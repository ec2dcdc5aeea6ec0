// Helpers of the run-format and import-rule tests: a fresh temporary directory, the material
// the synthetic runs are made of, and the message of an InputError.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "calibration/parameters_file.h"
#include "common/io.h"
#include "common/parameters.h"

namespace grainflow::calibration::test {

inline std::string temp_dir(const std::string& prefix, const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / (prefix + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

/// tau_p = 10 at gamma_dot = 0.1, c4 = 5: the viscous part c4 D is a large share of the
/// steady sigma_xy, as in the dry DEM (docs/model.md section 2).
inline CalibrationPoint material() {
  CalibrationPoint p;
  p.phi = 0.6;
  p.gamma_dot = 0.1;
  p.tau_p = {10, 0, "exact"};
  p.tau_f_model = INFINITY;
  const double c[4] = {-0.1, 0.9, 10, 5};
  for (int i = 0; i < 4; ++i) p.c[i] = {c[i], 0, "exact"};
  return p;
}

/// The message of the InputError f throws ("" if none).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace grainflow::calibration::test

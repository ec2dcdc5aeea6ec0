// Small scenes for the DEM tests (seconds, not minutes: the long physics runs are in
// examples/dem and benchmarks/).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/api.h"

namespace dem_test {

inline grainflow::dem::SceneConfig small_scene(long n = 108, double phi = 0.6, double gamma_dot = 0.5, double end = 2.0) {
  grainflow::dem::SceneConfig s;
  s.particles.number = n;
  s.particles.volume_fraction = phi;
  s.shear.shear_rate = gamma_dot;
  s.shear.end_time = end;
  s.run.sample_interval = 0.05;
  s.run.statistics = {"stress", "pressure", "fabric", "groups", "ages", "energy"};
  s.run.threads = 1;  // determinism, restart and energy tests set 2 (threads_test.cc compares counts)
  return s;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("grainflow_dem_test_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace dem_test

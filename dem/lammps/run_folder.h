// A run folder (stress.csv, ages.csv, summary.json; formats in docs/dem.md) written from plain
// data: what the LAMMPS engine measured, or what `grainflow dem import lammps` read from a
// LAMMPS user's files. The summary has the keys of the embedded engine's (steady window with
// block averages, dimensionless groups from the steady total stress).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/api.h"
#include "dem/measure/ages.h"

namespace grainflow::dem::lammps {

struct RunRecord {
  SceneConfig scene;                    // particles, contact, shear, seed, statistics
  std::vector<std::string> columns;     // of stress.csv, `t` first
  std::vector<std::vector<double>> rows;
  AgeStatistics live_ages, lifetimes;   // empty edges: no ages.csv
  double average_start = 0.0, average_end = 0.0;  // steady window
  double switch_time = -1.0;            // of the protocol, < 0: none
  std::array<double, 3> box{};
  double time_step = 0.0, contact_time = 0.0;
  std::string law_name = "parallel";
  std::map<std::string, double> law_parameters;
  double tau_f = 0.0;
  nlohmann::json preparation;           // null: not written
  std::string initial_state = "rest";   // steady: the folder starts in a sheared steady state (a branch)
  std::string replica_of;               // "" : not written (common/run_format.h, kReplicaKey)
  nlohmann::json performance = nlohmann::json::object();
};

/// The stress.csv columns for the statistics a scene asks for (as the embedded engine's).
std::vector<std::string> stress_columns(const RunConfig& run);

/// |dev A| and the angle (degrees from x) of the largest principal direction in the x-y plane
/// of a fabric tensor A = (Axx, Ayy, Azz, Axy, Axz, Ayz): the A_dev, A_angle columns.
std::array<double, 2> fabric_invariants(const double A[6]);

/// The steady window of a scene as the embedded engine chooses it: Run/Average start/end, or
/// auto = [t_s/2, t_s] before a switch at t_s, else the second half of the run.
std::pair<double, double> steady_window(const SceneConfig& scene, double switch_time);

/// The text of summary.json.
std::string summary_json(const RunRecord& record);

/// Writes stress.csv, ages.csv (if there are ages) and summary.json to dir (created).
void write_run_folder(const RunRecord& record, const std::string& dir);

}  // namespace grainflow::dem::lammps

// Run/Engine = lammps: the scene run through LAMMPS's C library (serial, or under
// `mpirun -n K`, one LAMMPS domain per rank), writing the same run folder as the embedded
// engine (docs/lammps.md). Built only when LAMMPS is found at configure time.
#pragma once

#include <string>

#include "dem/api.h"

namespace grainflow::dem::lammps {

/// Runs the scene in LAMMPS and writes stress.csv, ages.csv (with `ages`), summary.json and
/// lammps/{start.data, in.lammps, log.lammps} to out_dir (rank 0 writes). Throws InputError
/// naming the key for what LAMMPS cannot run (check_supported), std::runtime_error with
/// LAMMPS's message if a command fails. Every rank of MPI_COMM_WORLD must call it.
RunResult run(const SceneConfig& scene, const std::string& out_dir, const RunOptions& options);

}  // namespace grainflow::dem::lammps

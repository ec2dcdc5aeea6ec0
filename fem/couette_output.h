// Files of a Couette run: DIR/wall.csv, DIR/profiles.csv and a VTU/PVD series, all written
// atomically (CSV through a temporary renamed on close, VTU and PVD through write_file_atomic),
// so a run stopped by an error leaves complete files of what was computed.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/io.h"
#include "fem/couette.h"

namespace grainflow::fem {

class CouetteSolver;

class CouetteOutput {
 public:
  CouetteOutput(const CouetteSettings& settings, const CouetteSolver& solver);
  ~CouetteOutput();
  void wall(const WallSample& w);
  void profile(const Profile& p);
  /// One VTU frame: u at the nodes, cell averages of gamma_dot and the stress.
  void frame(double t, const Profile& p);
  void close();

 private:
  const CouetteSettings& settings_;
  const CouetteSolver& solver_;
  std::unique_ptr<CsvWriter> wall_, profiles_;
  std::vector<std::pair<double, std::string>> frames_;
  bool cylindrical_;
  bool controlled_;  // error-controlled steps: the step and the error estimate as columns
};

}  // namespace grainflow::fem

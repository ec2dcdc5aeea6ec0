// Throughput line of a long DEM run on stderr: every `every` seconds of wall time (not at
// all for runs shorter than that), the simulated time, particle-steps per second over the
// run so far and the ETA from that rate.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace grainflow::dem {

class ThroughputLine {
 public:
  ThroughputLine(std::string label, long particles, long total_steps, double dt, bool enabled, double every = 5.0)
      : label_(std::move(label)), n_(particles), total_(total_steps), dt_(dt), enabled_(enabled), every_(every),
        start_(std::chrono::steady_clock::now()), last_(start_) {}
  /// `done` steps taken in this process, the run is at step `at`.
  void update(long done, long at) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < every_) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = double(done) * double(n_) / el;
    const double eta = rate > 0 ? double(total_ - at) * double(n_) / rate : 0.0;
    std::fprintf(stderr, "%s: t = %.4g of %.4g, %.3g particle-steps/s, elapsed %.0f s, ETA %.0f s\n", label_.c_str(),
                 double(at) * dt_, double(total_) * dt_, rate, el, eta);
  }

 private:
  std::string label_;
  long n_, total_;
  double dt_;
  bool enabled_;
  double every_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace grainflow::dem

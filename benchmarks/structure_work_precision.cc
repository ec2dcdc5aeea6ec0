// Work-precision of the integrators on the structured_zr law (non-linear: no `exact`):
// implicit (SDIRK2 + Newton with the analytic Jacobian) and CVODE BDF on start-up from an
// unjammed rest state, reversal from steady shear and oscillatory shear; maximum relative
// stress error against CVODE at rtol 1e-13 versus run time, and the run-time ratio at equal
// error (log-log interpolation at 1e-6).
//   build/structure_work_precision [--quick]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "benchmarks/work_precision.h"
#include "common/io.h"
#include "constitutive/parameters.h"
#include "constitutive/point_driver/point_driver.h"

using namespace grainflow;
using namespace grainflow::constitutive;
using grainflow::benchmarks::Point;
using grainflow::benchmarks::print_ratios;
using grainflow::benchmarks::sweep;

namespace {

// The synthetic material of tests/unit/constitutive/structure_helpers.h, c4 constant so that
// the oscillatory path has no singular dc4/dt at the zero crossings of the rate.
ParameterValues structured_material(bool full) {
  ParameterValues v("Material");
  for (const auto& e : material_section().entries) v.set(e.name, e.default_value);
  const std::pair<const char*, const char*> kv[] = {
      {"Model", "structured_zr"}, {"Coefficient law", "dense"}, {"kappa", "0.5"}, {"gamma_min", "1e-6"},
      {"tau_f", "inf"}, {"c1", "-2"}, {"n1", "1"}, {"c2", "1"}, {"c3", "-1"}, {"n3", "-1"}, {"c4", "0.02"},
      {"fabric_rate", "20"}, {"fabric_amplitude", "0.2"}, {"network_build", "2"}, {"network_break", "20"},
      {"network_rest", "0.6"}};
  for (const auto& [k, val] : kv) v.set(k, val);
  // The full law: load-bearing fabric (20 states), gated creation and viscous part, misfit
  // exponent, fabric renewal and viscous floor, at the values of the seed-003 study
  // (examples/structure/README.md, B1).
  if (full) {
    const std::pair<const char*, const char*> extra[] = {
        {"network_build", "111"},           {"network_break", "7.6"},    {"network_break_exponent", "2.44"},
        {"network_fabric_rate", "0.78"},    {"network_viscous", "5.6"},  {"network_alignment", "0.21"},
        {"network_creation_alignment", "1.48"}, {"fabric_renewal", "0.19"}, {"network_viscous_floor", "0.05"}};
    for (const auto& [k, val] : extra) v.set(k, val);
  }
  return v;
}

// The three protocols for one material: a table per protocol and its ratio lines.
void run_law(const Model& model, bool quick, double target) {
  for (const char* kind : {"startup", "reversal", "oscillatory"}) {
    ShearProtocol p{kind, 1.5, 3.0, 8.0};
    p.amplitude = 2.0;
    p.frequency = 0.5;
    const auto path = make_shear_path(p);
    const InitialState init = std::string(kind) == "reversal" ? InitialState::steady : InitialState::rest;
    IntegrationSettings rs;
    rs.method = "cvode";
    rs.tolerance = 1e-13;
    const PointRun ref = run_point(model, *path, init, 0.6, rs, 0.1);
    std::printf("\n## %s\n%-10s %-12s %-12s %-12s\n", kind, "method", "setting", "error", "seconds");
    std::vector<std::pair<std::string, std::vector<Point>>> curves;
    for (const char* m : {"implicit", "cvode"}) {
      std::vector<double> settings;
      if (std::string(m) == "cvode") settings = {1e-4, 1e-6, 1e-8, 1e-10};
      else settings = {4e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
      if (quick) settings.resize(2);
      curves.push_back({m, sweep(model, *path, init, m, settings, ref)});
    }
    print_ratios(curves, "cvode", target, 2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const double target = 1e-6;
  for (const bool full : {false, true}) {
    const auto model = create_model(structured_material(full));
    std::printf(full ? "\n# work-precision, structured_zr, full law (20 states, study values), g = 1.5, t in [0, 8]\n"
                     : "# work-precision, structured_zr (dense law, beta=20 a_s=0.2 k_b=2 k_d=20), g = 1.5, t in [0, 8]\n");
    std::printf("# error = max_t |sigma - sigma_ref| / max_t |sigma_ref|, output every 0.1\n");
    run_law(*model, quick, target);
  }
  return 0;
}

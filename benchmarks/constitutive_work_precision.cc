// Work-precision of the constitutive integrators: for start-up, reversal and oscillatory
// shear, each method's maximum stress error against a tight reference versus its run time,
// and the run-time ratio against CVODE at equal error (log-log interpolation at 1e-8).
//   build/constitutive_work_precision [--quick]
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
#include "constitutive/zhang_rauenzahn.h"

using namespace grainflow;
using namespace grainflow::constitutive;
using grainflow::benchmarks::Point;
using grainflow::benchmarks::print_ratios;
using grainflow::benchmarks::sweep;

namespace {

ParameterValues jeffreys_material() {
  ParameterValues v("Material");
  for (const auto& e : material_section().entries) v.set(e.name, e.default_value);
  v.set("Coefficient law", "constant");
  v.set("c1", "0.3");
  v.set("c2", "2");
  v.set("c3", "-0.5");
  v.set("c4", "0.4");
  v.set("tau_p", "2");
  v.set("tau_f", "3");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const auto model = create_model(jeffreys_material());
  const double target = 1e-8;
  std::printf("# work-precision, co-rotational Jeffreys (c1=0.3 c2=2 c3=-0.5 c4=0.4 tau_p=2 tau_f=3), t in [0, 8]\n");
  std::printf("# error = max_t |sigma - sigma_ref| / max_t |sigma_ref|, output every 0.1\n");
  for (const char* kind : {"startup", "reversal", "oscillatory"}) {
    ShearProtocol p{kind, 1.5, 3.0, 8.0};
    p.amplitude = 2.0;
    p.frequency = 0.5;
    const auto path = make_shear_path(p);
    IntegrationSettings rs;
    rs.method = "cvode";
    rs.tolerance = 1e-14;
    const PointRun ref = run_point(*model, *path, InitialState::rest, 0.6, rs, 0.1);
    std::printf("\n## %s\n%-10s %-12s %-12s %-12s\n", kind, "method", "setting", "error", "seconds");
    std::vector<std::pair<std::string, std::vector<Point>>> curves;
    for (const char* m : {"exact", "implicit", "cvode"}) {
      std::vector<double> settings;
      if (std::string(m) == "cvode") settings = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
      else if (std::string(m) == "implicit") settings = {1e-1, 1e-2, 1e-3, 1e-4};
      else settings = {0.2, 0.1, 0.05, 0.02, 0.01};
      if (quick) settings.resize(2);
      curves.push_back({m, sweep(*model, *path, InitialState::rest, m, settings, ref)});
    }
    print_ratios(curves, "cvode", target, 1);
  }
  return 0;
}

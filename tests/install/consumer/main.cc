// Start-up of the co-rotational Jeffreys fluid at gamma_dot = 1 through the installed point
// driver: sigma_xy(t) approaches the steady value the model itself reports (docs/model.md).
#include <cmath>
#include <cstdio>

#include "constitutive/model.h"
#include "constitutive/parameters.h"
#include "constitutive/point_driver/loading_path.h"
#include "constitutive/point_driver/point_driver.h"

int main() {
  using namespace grainflow;
  using namespace grainflow::constitutive;
  ParameterValues material("Material");
  for (const auto& e : material_section().entries) material.set(e.name, e.default_value);
  material.set("Coefficient law", "constant");
  const auto model = create_model(material);
  const double phi = material.real("Volume fraction");
  const Mat3 L = simple_shear(1.0);
  const auto path = make_tabulated_path({0.0, 40.0}, {L, L});
  IntegrationSettings settings;
  settings.method = "cvode";
  const PointRun run = run_point(*model, *path, InitialState::rest, phi, settings, 1.0);
  const double sxy = run.samples.back().sigma(0, 1);
  const double steady = model->stress(model->steady_state(L, phi), L)(0, 1);
  std::printf("sigma_xy(40) = %.9g, steady %.9g, %zu samples\n", sxy, steady, run.samples.size());
  // 40 relaxation times after the start the transient is below 1e-6 of the steady stress.
  return std::isfinite(sxy) && std::abs(sxy - steady) <= 1e-5 * std::abs(steady) && steady != 0 ? 0 : 1;
}

#include "constitutive/integrators/integrator.h"

#include <sstream>

namespace grainflow::constitutive {

IntegrationSettings integration_settings(const ParameterValues& v) {
  IntegrationSettings s;
  s.method = v.text("Method");
  s.time_step = v.real("Time step");
  s.tolerance = v.real("Tolerance");
  if (!(s.time_step > 0)) throw InputError("Integration/Time step must be positive");
  if (!(s.tolerance > 0 && s.tolerance < 1)) throw InputError("Integration/Tolerance must lie in (0, 1)");
  return s;
}

std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& s, const Model&, const LoadingPath&) {
  ParameterValues v("Integration");
  std::ostringstream dt, tol, scale;
  dt.precision(17);
  tol.precision(17);
  scale.precision(17);
  dt << s.time_step;
  tol << s.tolerance;
  scale << s.stress_scale;
  v.set("Method", s.method);
  v.set("Time step", dt.str());
  v.set("Tolerance", tol.str());
  v.set("Stress scale", scale.str());
  return IntegratorRegistry::instance().create(s.method, v);
}

}  // namespace grainflow::constitutive

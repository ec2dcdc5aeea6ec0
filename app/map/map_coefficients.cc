#include "app/map/map_coefficients.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "calibration/steady_inversion.h"
#include "common/parameters.h"

namespace grainflow::map {

constitutive::ParametersFile map_parameters(const std::vector<MapPoint>& points, const std::string& source) {
  constitutive::ParametersFile f;
  f.fit_mode = "steady";
  f.stress = "total";  // the map's tau* and p* are of the total stress
  f.gamma_min = INFINITY;
  f.provenance["source"] = source;
  f.provenance["method"] = "steady inversion of each grid point (docs/map.md), tau_f = inf";
  for (const MapPoint& p : points) {
    std::ostringstream at;
    at << source << ": grid point C = " << p.C << ", K* = " << p.K_star;
    const Measured s[4] = {p.sigma_xx, p.sigma_yy, p.sigma_zz, p.sigma_xy};
    for (const Measured& m : s)
      if (!std::isfinite(m.value)) throw InputError(at.str() + " has no finite steady stress (sigma_* columns)");
    if (!(p.tau_p_gamma_dot.value > 0))
      throw InputError(at.str() + " has no tau_p (no exponential tail of the live contact ages): no table entry");
    constitutive::Vec6 mean = constitutive::Vec6::Zero();
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i = 0; i < 4; ++i) {
      mean[i] = s[i].value;
      // The map keeps only standard errors: components treated as independent.
      cov(i, i) = std::isfinite(s[i].se) ? s[i].se * s[i].se : 0.0;
    }
    constitutive::CalibrationPoint q;
    q.phi = p.C;
    q.gamma_dot = p.gamma_dot;
    q.tau_p = {p.tau_p_gamma_dot.value / p.gamma_dot, p.tau_p_gamma_dot.se / p.gamma_dot, "estimate"};
    q.tau_f_model = INFINITY;
    q.tau_f_model_note = "steady map: no cessation runs, no force relaxation";
    const calibration::SteadyInversion inv = calibration::invert_steady(mean, cov, p.gamma_dot, q.tau_p, q.tau_f_model);
    for (int i = 0; i < 4; ++i) q.c[i] = inv.c[i];
    q.runs = p.seeds;
    q.sources = {source};
    f.points.push_back(q);
    f.gamma_min = std::min(f.gamma_min, p.gamma_dot);
  }
  if (f.points.empty()) throw InputError(source + ": no grid points to tabulate");
  return f;
}

}  // namespace grainflow::map

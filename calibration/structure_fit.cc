#include "calibration/structure_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "calibration/residual_correlation.h"
#include "common/csv_table.h"
#include "constitutive/parameters.h"
#include "constitutive/point_driver/point_driver.h"
#include "constitutive/structure/structured_zr.h"

namespace grainflow::calibration {

using namespace constitutive;

namespace {

// Samples over all runs from which the objective's runs are integrated on several threads.
constexpr std::size_t kParallelSamples = 2000;

std::string real_text(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

const std::vector<std::string>& structure_fit_parameter_names() {
  static const std::vector<std::string> names = {"fabric_rate",      "fabric_amplitude", "network_build",
                                                 "network_break",    "network_exponent", "network_rest",
                                                 "network_viscous",  "network_cooperative", "network_alignment",
                                                 "network_fabric_rate", "network_creation_alignment",
                                                 "network_break_exponent", "network_viscous_floor", "fabric_renewal",
                                                 "network_break_phi_slope", "fabric_amplitude_phi_slope",
                                                 "network_break_contact",
                                                 "network_load_alignment", "network_unloading", "network_rigidity",
                                                 "network_collapse", "network_break_pressure_exponent",
                                                 "network_rigidity_jamming", "network_rigidity_jamming_width",
                                                 "network_extension_stiffness", "network_extension_opening",
                                                 "network_load_opening", "network_load_exponent", "Z_ss",
                                                 "Z_offset"};
  return names;
}

std::unique_ptr<Model> structured_model(const ParameterValues& material) {
  ParameterValues m = material;
  // Keys the caller did not give take their declared defaults.
  for (const auto& e : material_section().entries)
    if (!m.has(e.name)) m.set(e.name, e.default_value);
  m.set("Model", "structured_zr");
  return create_model(m);
}

StructureSeries structure_series(const Model& model, const StructureRun& run, const StructureIntegration& integration,
                                 const NetworkScale& scale) {
  const ProtocolSpec& p = run.protocol;
  const ShearProtocol sp = point_history(p);
  const auto path = make_shear_path(sp);
  IntegrationSettings settings;
  settings.method = integration.method;
  settings.time_step = integration.time_step;
  settings.tolerance = integration.tolerance;
  auto integrator = create_integrator(settings, model, *path);
  const bool structured = model.state_size() >= StructuredZR::kFabric + 6;

  const bool steady_start = run.steady_start || p.steady_start;
  const auto* law = dynamic_cast<const StructuredZR*>(&model);
  State y = steady_start ? model.steady_state(path->L(0.0), run.phi) : model.rest_state(run.phi);
  // Start-up: from rest (the jump rule with c4 at rest) or from the streaming state, whose
  // grains already move with the shear profile (the DEM start): sigma_p = 0, no jump.
  if (!integration.streaming_start && !steady_start) model.jump(y, Mat3::Zero(), path->L(0.0));
  if (run.measured_start && !steady_start && !run.t.empty()) {
    if (structured && !run.Z.empty()) {
      y[StructuredZR::kZeta] = std::max(0.0, scale.zeta(run.Z.front()));
      // Fewer than one contact per grain makes no fabric (a handful of pairs): isotropic then.
      if (!run.fabric.empty() && run.Z.front() >= 1) {
        y.segment<6>(StructuredZR::kFabric) = run.fabric.front();
        if (model.state_size() > StructuredZR::kNetworkFabric)
          y.segment<6>(StructuredZR::kNetworkFabric) = run.fabric.front();
      }
    }
    // The DEM's stress at t0 is that of the packing before it is sheared: structural. Inside a
    // start-up (sheared_start) the packing is sheared: the part the law carries viscously in
    // this state (its stress with sp = 0) is not structure.
    Vec6 structural = run.stress.front();
    if (run.sheared_start) {
      State bare = y;
      bare.head<6>().setZero();
      structural -= to_voigt(model.stress(bare, path->L(0.0)));
    }
    y.head<6>() = structural;
    // sigma = h(zeta) sp + ...: the measured stress is what the network carries.
    if (law && structured && !run.Z.empty()) y.head<6>() /= law->carried_share(y[StructuredZR::kZeta], y[StructuredZR::kPhi]);
  }
  if (law && run.measured_start && !steady_start && !run.t.empty()) {
    try {
      law->check_admissible(y, "at the measured start (t = " + real_text(run.t.front()) + ") of run '" + run.label + "'");
    } catch (const NumericalError& e) {
      throw InputError(e.what());  // the data, not the integration
    }
  }
  StructureSeries out;
  out.stress.resize(run.t.size());
  out.zeta.resize(run.t.size());
  out.fabric.resize(run.t.size());
  const double ts = sp.switch_time;
  const bool has_switch = grainflow::has_switch(sp) && std::isfinite(p.switch_time);
  bool switched = false;
  double t = 0;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    const double ti = std::max(0.0, run.t[i] - p.t0);
    const bool after = i >= run.switch_index;
    // Advance to the switch first if this sample is after it.
    if (has_switch && after && !switched) {
      if (ts > t) integrator->advance(model, y, t, ts, *path);
      t = std::max(t, ts);
      model.jump(y, path->L_before(ts), path->L(ts));
      integrator->reset();
      switched = true;
    }
    const double target = (has_switch && !after) ? std::min(ti, ts) : ti;
    if (target > t) {
      integrator->advance(model, y, t, target, *path);
      t = target;
    }
    if (!y.allFinite()) check_finite(y, "in the structure series of run '" + run.label + "'");
    if (law) law->check_admissible(y, "at t = " + real_text(run.t[i]) + " of run '" + run.label + "'");
    const Mat3 L = (has_switch && !after && t >= ts) ? path->L_before(ts) : path->L(t);
    out.stress[i] = to_voigt(model.stress(y, L));
    out.zeta[i] = structured ? y[StructuredZR::kZeta] : 1.0;
    out.fabric[i] = structured ? Vec6(y.segment<6>(StructuredZR::kFabric)) : Vec6::Zero();
  }
  return out;
}

StructureBounds structure_fit_bounds(const std::string& name) {
  if (name == "fabric_rate") return {0.05, 500, 10};
  if (name == "fabric_amplitude") return {1e-4, 1.15, 0.1};  // <= 2/sqrt 3 (the law's domain)
  if (name == "network_build") return {1e-3, 1000, 1};
  if (name == "network_break") return {0, 1000, 10};
  if (name == "network_exponent") return {0, 8, 1};
  if (name == "network_rest") return {0, 2, 1};
  if (name == "network_viscous") return {0, 8, 1};
  if (name == "network_cooperative") return {0, 1, 0.5};
  if (name == "network_alignment") return {0, 16, 1};
  if (name == "network_fabric_rate") return {0.1, 500, 5};
  if (name == "network_creation_alignment") return {0, 16, 1};
  if (name == "network_break_exponent") return {1, 8, 1};
  if (name == "network_viscous_floor") return {0, 0.999, 0.05};
  if (name == "fabric_renewal") return {0, 1.15, 0.1};
  // exp(+-300 x 0.02): a factor 400 between states 0.02 apart, far beyond what the DEM shows.
  if (name == "network_break_phi_slope") return {-300, 300, 50};
  // exp(+-100 x 0.02): a factor 7 in the fabric amplitude between states 0.02 apart (the DEM: 2).
  if (name == "fabric_amplitude_phi_slope") return {-100, 100, 20};
  if (name == "network_break_contact") return {0, 1, 0.5};
  if (name == "network_load_alignment") return {0, 16, 1};
  if (name == "network_unloading") return {0, 64, 1};
  if (name == "network_rigidity") return {0, 0.99, 0.5};
  // k_f g: up to 200 per unit strain, a floppy network gone within a strain of 0.01 (the DEM's
  // unjammed phi 0.58 loses 30-64 % of its contacts within a strain of 0.02 after turns by
  // 45-90 degrees).
  if (name == "network_collapse") return {0, 200, 10};
  // (p_ref/p_n)^nu: nu = 4 makes a network at half its steady pressure lose contacts 16 x faster.
  if (name == "network_break_pressure_exponent") return {0, 4, 1};
  // Frictional spheres jam between random loose (~0.55) and random close packing (~0.64).
  if (name == "network_rigidity_jamming") return {0.55, 0.64, 0.6};
  // From a step (0.001: the threshold rises within 0.005 in phi) to a slope across all states.
  if (name == "network_rigidity_jamming_width") return {0.001, 0.05, 0.005};
  // K_e [stress]: the DEM's steady shear gives ~940 at phi 0.60 and 0.62 (docs/structure.md,
  // "Why K_e"); no fitted protocol turns past 90 degrees, so it is set, not fitted.
  if (name == "network_extension_stiffness") return {0, 1e5, 1000};
  if (name == "network_extension_opening") return {0, 1, 0.5};
  // k_u g: up to 200 per unit strain, the unsupported contacts gone within a strain of 0.01.
  if (name == "network_load_opening") return {0, 200, 10};
  // Z/Z_ss = (p/p_ss)^kappa_u: the DEM's start-ups give ~0.1 at phi 0.60 and 0.62 and ~1 at 0.58.
  if (name == "network_load_exponent") return {0.01, 2, 0.1};
  if (name == "Z_ss") return {0.1, 12, 5};
  if (name == "Z_offset") return {0, 6, 1};
  std::string known;
  for (const auto& n : structure_fit_parameter_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("structure fit: unknown parameter '" + name + "'; known: " + known);
}

NoiseLevels noise_levels_of(const StructureRun& run, const StructureFitSettings& settings) {
  // A run's own noise levels (its state's, or those reweighting gave it) where given, else the fit's.
  auto level = [](double own, double fit) { return std::isfinite(own) ? own : fit; };
  return {level(run.stress_noise, settings.stress_noise), level(run.Z_noise, settings.Z_noise),
          level(run.fabric_noise, settings.fabric_noise)};
}

namespace {

// The stress and fabric components a run's residuals compare: xx yy zz xy (fabric xx yy xy),
// and for a rotation of the shear direction in the flow-vorticity plane also xz yz, where the
// turned shear puts its stress and fabric.
std::vector<int> stress_components(const StructureRun& run) {
  return run.protocol.kind == "rotation" ? std::vector<int>{0, 1, 2, 3, 4, 5} : std::vector<int>{0, 1, 2, 3};
}
std::vector<int> fabric_components(const StructureRun& run) {
  return run.protocol.kind == "rotation" ? std::vector<int>{0, 1, 3, 4, 5} : std::vector<int>{0, 1, 3};
}

// Residuals of one run, appended to r: stress xx yy zz xy, Z, fabric xx yy xy (where given).
void append_residuals(const StructureRun& run, const StructureSeries& m, const NetworkScale& z, const StructureFitSettings& s,
                      std::vector<double>& r, double* ss, double* zs, double* fs) {
  const NoiseLevels level = noise_levels_of(run, s);
  const double stress_noise = level.stress, Z_noise = level.Z, fabric_noise = level.fabric;
  double a2 = 0, b2 = 0, c2 = 0;
  long na = 0, nb = 0, nc = 0;
  for (std::size_t i = run.fitted_from; i < run.t.size(); ++i) {
    for (int k : stress_components(run)) {
      const double v = (m.stress[i][k] - run.stress[i][k]) / stress_noise;
      r.push_back(v), a2 += v * v, ++na;
    }
    if (!run.Z.empty()) {
      const double v = (z.Z(m.zeta[i]) - run.Z[i]) / Z_noise;
      r.push_back(v), b2 += v * v, ++nb;
    }
    if (!run.fabric.empty())
      for (int k : fabric_components(run)) {
        const double v = (m.fabric[i][k] - run.fabric[i][k]) / fabric_noise;
        r.push_back(v), c2 += v * v, ++nc;
      }
  }
  *ss = na ? std::sqrt(a2 / na) : NAN;
  *zs = nb ? std::sqrt(b2 / nb) : NAN;
  *fs = nc ? std::sqrt(c2 / nc) : NAN;
}

}  // namespace

StructureFitResult fit_structure(const std::vector<StructureRun>& runs, const StructureFitSettings& settings) {
  if (runs.empty()) throw InputError("structure fit: no runs");
  if (!(settings.stress_noise > 0 && settings.Z_noise > 0 && settings.fabric_noise > 0))
    throw InputError("structure fit: noise levels must be positive");
  for (const auto& run : runs)
    if (run.stress.size() != run.t.size() || (!run.Z.empty() && run.Z.size() != run.t.size()) ||
        (!run.fabric.empty() && run.fabric.size() != run.t.size()))
      throw InputError("structure fit: run '" + run.label + "' has series of different lengths");

  ParameterValues base = settings.material;
  for (const auto& e : material_section().entries)
    if (!base.has(e.name)) base.set(e.name, e.default_value);
  base.set("Model", "structured_zr");

  const int n = int(settings.free.size());
  LeastSquaresProblem q;
  q.lower.resize(n), q.upper.resize(n), q.typical.resize(n);
  Eigen::VectorXd p0(n);
  for (int j = 0; j < n; ++j) {
    const StructureBounds b = structure_fit_bounds(settings.free[j]);
    q.lower[j] = b.lower, q.upper[j] = b.upper, q.typical[j] = b.typical;
    p0[j] = settings.free[j] == "Z_ss"       ? settings.network.Z_ss
            : settings.free[j] == "Z_offset" ? settings.network.Z_offset
                                             : base.real(settings.free[j]);
    const double given = p0[j];
    p0[j] = std::min(std::max(p0[j], b.lower), b.upper);
    // Scoring a law: its keys are what is scored, never moved into the box.
    if (settings.search == "none" && p0[j] != given)
      throw InputError("structure fit (search none): " + settings.free[j] + " = " + real_text(given) +
                       " lies outside the box of the fit [" + real_text(b.lower) + ", " + real_text(b.upper) +
                       "]; leave it out of the free keys to score it");
  }
  auto apply = [&](const Eigen::VectorXd& p, ParameterValues& m, NetworkScale& z) {
    m = base;
    z = settings.network;
    for (int j = 0; j < n; ++j) {
      if (settings.free[j] == "Z_ss")
        z.Z_ss = p[j];
      else if (settings.free[j] == "Z_offset")
        z.Z_offset = p[j];
      else
        m.set(settings.free[j], real_text(p[j]));
    }
  };
  std::vector<double> srms(runs.size()), zrms(runs.size()), frms(runs.size());
  // Threads pay for several runs of many samples (the DEM studies: 6 runs of 400-1300); a few
  // short series (the synthetic tests) cost more in the threads' wake-ups than they gain.
  std::size_t samples = 0;
  for (const auto& run : runs) samples += run.t.size();
  const bool parallel = runs.size() > 1 && samples >= kParallelSamples;
  std::vector<std::vector<int>> rows(runs.size());
  q.residuals = [&](const Eigen::VectorXd& p) {
    ParameterValues m;
    NetworkScale z;
    apply(p, m, z);
    const auto model = create_model(m);
    // The runs are independent: integrated on the threads OpenMP gives the process, each into
    // its own residual block, joined in run order (the same residuals on any thread count).
    std::vector<std::vector<double>> block(runs.size());
    std::vector<std::exception_ptr> error(runs.size());
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
#endif
    for (std::size_t k = 0; k < runs.size(); ++k) {
      try {
        // The run's state has its own measured steady coordination number where given.
        const NetworkScale zk = network_scale_of(runs[k], z);
        StructureSeries series;
        try {
          series = structure_series(*model, runs[k], settings.integration, zk);
        } catch (const NumericalError&) {
          // A trial point where the model fails is a bad point, not an error of the fit.
          series.stress.assign(runs[k].t.size(), Vec6::Constant(1e6 * settings.stress_noise));
          series.zeta.assign(runs[k].t.size(), 1e6);
          series.fabric.assign(runs[k].t.size(), Vec6::Constant(1e6));
        }
        append_residuals(runs[k], series, zk, settings, block[k], &srms[k], &zrms[k], &frms[k]);
      } catch (...) {
        error[k] = std::current_exception();  // no exception may leave the parallel loop
      }
    }
    for (const auto& e : error)
      if (e) std::rethrow_exception(e);
    std::vector<double> r;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const int first = int(r.size());
      r.insert(r.end(), block[k].begin(), block[k].end());
      rows[k].resize(block[k].size());
      for (std::size_t i = 0; i < rows[k].size(); ++i) rows[k][i] = first + int(i);
    }
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(r.data(), Eigen::Index(r.size())));
  };

  StructureFitResult out;
  if (settings.search == "global") {
    GlobalSearchResult g = global_least_squares(q, p0, settings.global, settings.options);
    out.least_squares = std::move(g.best);
    out.search_method = g.method;
    out.global_evaluations = g.evaluations;
    out.local_rss = g.local_rss;
  } else if (settings.search == "none") {
    // No step: the Jacobian and covariance at the keys given (with no free key, none). At the
    // keys a fit ended at, on its runs, that is the fit's own covariance.
    if (n > 0) {
      LeastSquaresOptions at_the_law = settings.options;
      at_the_law.max_iterations = 0;
      at_the_law.restarts = 0;
      out.least_squares = solve_least_squares(q, p0, at_the_law);
      out.least_squares.message = "no fit (search none): the given law scored, its covariance over the free keys there";
    } else {
      out.least_squares.p = Eigen::VectorXd(0);
      out.least_squares.sigma = Eigen::VectorXd(0);
      out.least_squares.message = "no fit (search none): the given law scored";
    }
    out.least_squares.converged = true;
    out.search_method = "none";
  } else if (settings.search != "local") {
    throw InputError("structure fit: search must be local, global or none, not '" + settings.search + "'");
  }
  if (settings.search == "local" && (settings.starts < 1 || settings.starts > 3))
    throw InputError("structure fit: starts must be 1, 2 or 3");
  for (int k = 0; settings.search == "local" && k < settings.starts; ++k) {
    Eigen::VectorXd start = p0;
    const double f = k == 0 ? 1.0 : k == 1 ? 0.5 : 2.0;
    for (int j = 0; j < n; ++j) start[j] = std::min(std::max(f * p0[j], q.lower[j]), q.upper[j]);
    LeastSquaresResult r = solve_least_squares(q, start, settings.options);
    if (k == 0 || (r.converged && (!out.least_squares.converged || r.rss < out.least_squares.rss)))
      out.least_squares = std::move(r);
  }
  out.names = settings.free;
  out.value = out.least_squares.p;
  out.sigma = out.least_squares.sigma;
  apply(out.value, out.material, out.network);
  if (!(out.network.Z_offset < out.network.Z_ss))
    throw InputError("structure fit: Z_offset must stay below Z_ss");
  const Eigen::VectorXd r = q.residuals(out.value);  // also fills the per-run RMS at the solution
  if (settings.search == "none") {
    out.least_squares.rss = r.squaredNorm();
    out.least_squares.residual_count = int(r.size());
  }
  out.stress_rms = srms, out.Z_rms = zrms, out.fabric_rms = frms;
  out.run_rows = rows;
  // Each run's residuals are samples of its streams (stress components, Z, fabric components,
  // in append_residuals' order): their correlation in time scales the covariance.
  std::vector<ResidualStream> streams;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const long ns = long(stress_components(runs[k]).size()), nz = runs[k].Z.empty() ? 0 : 1,
               nf = runs[k].fabric.empty() ? 0 : long(fabric_components(runs[k]).size());
    const long stride = ns + nz + nf;
    const long samples = long(runs[k].t.size()) - long(std::min(runs[k].fitted_from, runs[k].t.size()));
    if (rows[k].empty() || stride == 0) continue;
    for (long c = 0; c < stride; ++c) streams.push_back({rows[k].front() + c, stride, samples});
  }
  if (out.least_squares.jacobian.rows() == r.size())
    out.inefficiency = covariance_inefficiency(r, out.least_squares.jacobian, streams);
  if (out.search_method.empty()) out.search_method = "local";
  return out;
}

std::vector<NoiseLevels> noise_levels(const std::vector<StructureRun>& runs, const StructureFitSettings& settings) {
  std::vector<NoiseLevels> out;
  for (const auto& r : runs) out.push_back(noise_levels_of(r, settings));
  return out;
}

void scale_noise_by_misfit(std::vector<StructureRun>& runs, const std::vector<NoiseLevels>& floor,
                           const StructureFitSettings& settings, const StructureFitResult& fit) {
  if (fit.stress_rms.size() != runs.size() || floor.size() != runs.size())
    throw std::logic_error("scale_noise_by_misfit: the fit or the floor is not of these runs");
  const std::vector<NoiseLevels> used = noise_levels(runs, settings);
  // No residual of a quantity (NaN RMS): its level is left as it is.
  auto scaled = [](double level, double rms, double lowest) {
    return std::isfinite(rms) ? std::max(lowest, level * rms) : level;
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].stress_noise = scaled(used[k].stress, fit.stress_rms[k], floor[k].stress);
    runs[k].Z_noise = scaled(used[k].Z, fit.Z_rms[k], floor[k].Z);
    runs[k].fabric_noise = scaled(used[k].fabric, fit.fabric_rms[k], floor[k].fabric);
  }
}

NetworkScale network_scale_of(const StructureRun& run, const NetworkScale& fit) {
  NetworkScale z = fit;
  if (std::isfinite(run.Z_ss)) z.Z_ss = run.Z_ss;
  return z;
}

void count_shared_samples_once(std::vector<StructureRun>& runs) {
  for (std::size_t k = 0; k < runs.size(); ++k) {
    StructureRun& b = runs[k];
    for (std::size_t j = 0; j < k; ++j) {
      const StructureRun& a = runs[j];
      if (a.Z.empty() != b.Z.empty() || a.fabric.empty() != b.fabric.empty()) continue;
      std::size_t n = 0;
      while (n < a.t.size() && n < b.t.size() && a.t[n] == b.t[n] && a.stress[n] == b.stress[n] &&
             (a.Z.empty() || a.Z[n] == b.Z[n]) && (a.fabric.empty() || a.fabric[n] == b.fabric[n]))
        ++n;
      b.fitted_from = std::max(b.fitted_from, n);
    }
  }
}

void start_after_gap_closing(StructureRun& run, double gap_strain) {
  if (!(gap_strain > 0) || run.steady_start || !run.measured_start || run.preparation == "jammed" || run.t.empty())
    return;
  const double g = std::abs(run.protocol.shear_rate), t0 = run.t.front();
  std::size_t k = 0;
  while (k < run.t.size() && g * (run.t[k] - t0) < gap_strain * (1 - 1e-6)) ++k;
  if (k == 0) return;
  if (k >= run.switch_index || k >= run.t.size())
    throw InputError("Structure/Gap closing strain = " + real_text(gap_strain) + ": run '" + run.label +
                     "' has no sample before its switch after that strain");
  auto drop = [k](auto& v) {
    if (!v.empty()) v.erase(v.begin(), v.begin() + std::ptrdiff_t(k));
  };
  drop(run.t), drop(run.stress), drop(run.Z), drop(run.fabric);
  run.switch_index -= k;
  run.protocol.t0 = run.t.front();
  run.sheared_start = true;
}

StructureRun structure_run_of(const DemRun& run, StressPart part) {
  StructureRun r;
  r.label = run.label();
  r.protocol = protocol_of(run);
  r.phi = run.summary.volume_fraction;
  r.t = run.stress.t;
  r.switch_index = run.protocol.switch_index;
  r.preparation = run.summary.preparation;
  r.steady_start = run.summary.initial_state == "steady";
  r.replica = run.replica_key();
  for (std::size_t i = 0; i < run.stress.size(); ++i) r.stress.push_back(run.stress.stress(i, part));
  r.Z = run.stress.Z;
  const CsvTable table = CsvTable::read(run.dir + "/stress.csv");
  if (table.has("Axx") && table.has("Ayy") && table.has("Axy")) {
    const auto& xx = table.column("Axx");
    const auto& yy = table.column("Ayy");
    const auto& xy = table.column("Axy");
    const bool has_zz = table.has("Azz");
    for (std::size_t i = 0; i < table.rows(); ++i) {
      const double zz = has_zz ? table.column("Azz")[i] : 0.0;
      const double tr = (xx[i] + yy[i] + zz) / 3.0;
      Vec6 a;
      a << xx[i] - tr, yy[i] - tr, zz - tr, xy[i], table.has("Axz") ? table.column("Axz")[i] : 0.0,
          table.has("Ayz") ? table.column("Ayz")[i] : 0.0;
      r.fabric.push_back(a);
    }
    if (r.fabric.size() != r.t.size()) r.fabric.clear();
  }
  return r;
}

}  // namespace grainflow::calibration

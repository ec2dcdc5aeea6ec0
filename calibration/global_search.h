// A global strategy for bounded least squares whose objective has several minima (the
// structure fit: docs/structure.md, "Calibration"): a search over the whole box, then the
// local Levenberg-Marquardt polish of calibration/least_squares from the best points found.
//
// - nlopt (when grainflow is built with NLopt): MLSL on a low-discrepancy (Sobol) sequence
//   with BOBYQA as its local search, in the unit cube the box is mapped to; then LM from
//   its best point and from the given start.
// - halton (always available): `samples` points of a Halton sequence, shifted by a
//   seed-dependent random vector (Cranley-Patterson rotation), evaluated once each; LM from
//   the `polished` best of them and from the given start.
// The box is mapped to [0, 1]^n per parameter: linearly when its range is within two decades
// of the parameter's typical size, else geometrically (p = lower + t (exp(u ln(1 + (upper -
// lower)/t)) - 1), t the typical size), so that rates spanning decades are sampled per
// decade. Each start gets a short LM polish (brief_iterations); the one with the smallest
// residual sum is then polished to the end (LeastSquaresOptions: iterations and restarts).
#pragma once

#include <string>
#include <vector>

#include "calibration/least_squares.h"

namespace grainflow::calibration {

struct GlobalSearchOptions {
  std::string method = "auto";  // auto (nlopt if available, else halton) | nlopt | halton
  unsigned seed = 1;            // the sequence's random shift, NLopt's random seed
  int samples = 64;             // halton: points evaluated over the box
  int polished = 16;            // halton: the best points polished by LM (>= 16 recommended)
  int evaluations = 600;        // nlopt: objective evaluations of the global phase
  int brief_iterations = 20;    // LM iterations of each start's polish; the best is polished to the end
};

struct GlobalSearchResult {
  LeastSquaresResult best;
  std::string method;           // what ran: nlopt or halton
  int evaluations = 0;          // objective evaluations of the global phase
  std::vector<double> local_rss;  // RSS of every start after its short polish, in the order they ran
};

/// True when built with NLopt (NLopt::nlopt found at configure time).
bool have_nlopt();

/// Global search then LM polish. Every bound must be finite. Throws InputError for an unknown
/// method or for nlopt without NLopt.
GlobalSearchResult global_least_squares(const LeastSquaresProblem& problem, const Eigen::VectorXd& p0,
                                        const GlobalSearchOptions& options, const LeastSquaresOptions& local = {});

/// The unit-cube map of the search (exposed for the tests): parameter j at u in [0, 1].
double from_unit(const LeastSquaresProblem& problem, int j, double u);
double to_unit(const LeastSquaresProblem& problem, int j, double p);

/// Point k (k >= 1) of the Halton sequence in n <= 32 dimensions, shifted by `shift` modulo 1.
Eigen::VectorXd halton_point(long k, const Eigen::VectorXd& shift);

}  // namespace grainflow::calibration

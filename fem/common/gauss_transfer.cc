#include "fem/common/gauss_transfer.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace grainflow::fem {

namespace {

// The Lagrange basis through the Gauss points xi (on [0, 1]) at s.
void lagrange(const std::vector<double>& xi, double s, std::vector<double>& l) {
  const std::size_t n = xi.size();
  l.assign(n, 1.0);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k)
      if (k != j) l[j] *= (s - xi[k]) / (xi[j] - xi[k]);
}

// Legendre polynomials P_0 .. P_{n-1} at s in [-1, 1]: a well-conditioned basis of the
// least-squares fit.
void legendre(int n, double s, double* p) {
  p[0] = 1;
  if (n > 1) p[1] = s;
  for (int k = 2; k < n; ++k) p[k] = ((2 * k - 1) * s * p[k - 1] - (k - 1) * p[k - 2]) / k;
}

}  // namespace

std::vector<double> transfer_gauss_values(const std::vector<double>& old_cells, const std::vector<double>& new_cells,
                                          const GaussLayout& gauss, int components, const std::vector<double>& values) {
  const int nq = int(gauss.points.size());
  const std::size_t n_old = old_cells.size() / 2, n_new = new_cells.size() / 2;
  if (values.size() != n_old * nq * components) throw std::invalid_argument("transfer_gauss_values: value layout");
  // Old cells sorted by their left end.
  std::vector<std::size_t> order(n_old);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return old_cells[2 * a] < old_cells[2 * b]; });
  std::vector<double> left(n_old);
  for (std::size_t i = 0; i < n_old; ++i) left[i] = old_cells[2 * order[i]];
  // The sorted old cell containing x (the last whose left end is at or before x).
  auto containing = [&](double x) {
    const auto it = std::upper_bound(left.begin(), left.end(), x);
    return it == left.begin() ? std::size_t(0) : std::size_t(it - left.begin() - 1);
  };
  // The old cell c's polynomial of component k at x.
  std::vector<double> l;
  auto evaluate = [&](std::size_t c, double x, double* out) {
    const double a = old_cells[2 * c], b = old_cells[2 * c + 1];
    lagrange(gauss.points, (x - a) / (b - a), l);
    for (int k = 0; k < components; ++k) {
      double v = 0;
      for (int q = 0; q < nq; ++q) v += l[q] * values[(c * nq + q) * components + k];
      out[k] = v;
    }
  };

  std::vector<double> out(n_new * nq * components);
  std::vector<double> p(nq);
  for (std::size_t c = 0; c < n_new; ++c) {
    const double a = new_cells[2 * c], b = new_cells[2 * c + 1], eps = 1e-10 * (b - a);
    const std::size_t first = containing(a + eps), last = containing(b - eps);
    const std::size_t of = order[first];
    const bool inside = first == last;
    const bool union_of_old = !inside && std::abs(old_cells[2 * of] - a) <= eps &&
                              std::abs(old_cells[2 * order[last] + 1] - b) <= eps;
    if (inside || !union_of_old) {
      for (int q = 0; q < nq; ++q) {
        const double x = a + (b - a) * gauss.points[q];
        evaluate(inside ? of : order[containing(x)], x, &out[(c * nq + q) * components]);
      }
      continue;
    }
    // Coarsening: weighted least squares of degree nq - 1 over the old Gauss points.
    const std::size_t m = (last - first + 1) * nq;
    Eigen::MatrixXd A(m, nq);
    Eigen::MatrixXd rhs(m, components);
    std::size_t row = 0;
    for (std::size_t i = first; i <= last; ++i) {
      const std::size_t o = order[i];
      const double oa = old_cells[2 * o], ob = old_cells[2 * o + 1];
      for (int q = 0; q < nq; ++q, ++row) {
        const double x = oa + (ob - oa) * gauss.points[q];
        const double w = std::sqrt(gauss.weights[q] * (ob - oa));
        legendre(nq, 2 * (x - a) / (b - a) - 1, p.data());
        for (int j = 0; j < nq; ++j) A(row, j) = w * p[j];
        for (int k = 0; k < components; ++k) rhs(row, k) = w * values[(o * nq + q) * components + k];
      }
    }
    const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(rhs);
    for (int q = 0; q < nq; ++q) {
      legendre(nq, 2 * gauss.points[q] - 1, p.data());
      for (int k = 0; k < components; ++k) {
        double v = 0;
        for (int j = 0; j < nq; ++j) v += coef(j, k) * p[j];
        out[(c * nq + q) * components + k] = v;
      }
    }
  }
  return out;
}

}  // namespace grainflow::fem

// Threads of the DEM engine (OpenMP when the build has it, else one thread). Every parallel
// phase splits its index range into equal contiguous parts, one per thread, so that a run
// with a given thread count repeats bit for bit, and reduces per-thread partial results in
// thread order (docs/dem.md, "Threads").
#pragma once

#include <cstddef>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace grainflow::dem {

/// Threads the process may use (Run/Threads = 0): OMP_NUM_THREADS, else the cores it may run on.
inline int available_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Index and size of the team of the innermost parallel region (0 and 1 outside one).
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

/// Part t of T of the range [0, n): equal contiguous parts in thread order.
inline std::pair<std::size_t, std::size_t> part_of(std::size_t n, int t, int T) {
  return {n * std::size_t(t) / std::size_t(T), n * std::size_t(t + 1) / std::size_t(T)};
}

/// Runs body(begin, end, t) on T threads over equal parts of [0, n) (serially for T = 1).
template <class Body>
void for_parts(std::size_t n, int T, Body&& body) {
  if (T <= 1) {
    body(std::size_t(0), n, 0);
    return;
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(T)
  {
    const int t = thread_index(), tt = team_size();
    const auto r = part_of(n, t, tt);
    body(r.first, r.second, t);
  }
#else
  body(std::size_t(0), n, 0);
#endif
}

/// Combines body(begin, end) over equal parts of [0, n) on T threads in thread order:
/// combine(...combine(combine(init, part 0), part 1)..., part T-1), the same for every run
/// with T threads.
template <class Value, class Body, class Combine>
Value reduce_parts(std::size_t n, int T, Value init, Body&& body, Combine&& combine) {
  if (T <= 1) return combine(init, body(std::size_t(0), n));
  Value partial[256];
  int used = 1;
  for_parts(n, T > 256 ? 256 : T, [&](std::size_t b, std::size_t e, int t) {
    partial[t] = body(b, e);
    if (t == 0) used = team_size();
  });
  for (int t = 0; t < used; ++t) init = combine(init, partial[t]);
  return init;
}

}  // namespace grainflow::dem

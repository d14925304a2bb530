// Sums whose value does not depend on the number of threads: fixed chunks (independent of
// the thread count) are summed in parallel, and the chunk sums are added in order.
#pragma once

#include <algorithm>
#include <vector>

namespace lsma {

inline constexpr int deterministic_chunk = 4096;

template <class Term>
double deterministic_sum(int n, Term term) {
  const int chunks = (n + deterministic_chunk - 1) / deterministic_chunk;
  std::vector<double> partial(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    double s = 0.0;
    const int end = std::min(n, (c + 1) * deterministic_chunk);
    for (int i = c * deterministic_chunk; i < end; ++i) s += term(i);
    partial[c] = s;
  }
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

}  // namespace lsma

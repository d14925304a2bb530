// Sums whose value depends on nothing but the terms: each thread adds its share of the terms
// exactly (core/exact_sum.hpp), the threads' partial sums are merged exactly, and the total is
// rounded once. The same bits for any thread count, any split of the terms (MPI ranks
// included, docs/parallel.md "Global sums") and any order; the value is the exact sum
// correctly rounded.
#pragma once

#include <algorithm>

#include "lsma/core/exact_sum.hpp"

namespace lsma {

/// Terms are handed to the threads in chunks of this many (a thread's loop over a chunk may
/// batch work, as element_corotated_energy does).
inline constexpr int deterministic_chunk = 4096;

/// chunk(first, last, sum) adds the terms first .. last - 1 to `sum`; the chunks run in
/// parallel. Returns the exact total (to be rounded by value(), or merged with other shares).
template <class Chunk>
ExactSum deterministic_chunked_exact_sum(int n, Chunk chunk) {
  const int chunks = (n + deterministic_chunk - 1) / deterministic_chunk;
  ExactSum total;
#pragma omp parallel if (chunks > 1)
  {
    ExactSum mine;
#pragma omp for schedule(static) nowait
    for (int c = 0; c < chunks; ++c)
      chunk(c * deterministic_chunk, std::min(n, (c + 1) * deterministic_chunk), mine);
#pragma omp critical(lsma_deterministic_sum)
    total += mine;
  }
  return total;
}

/// The same, rounded.
template <class Chunk>
double deterministic_chunked_sum(int n, Chunk chunk) {
  return deterministic_chunked_exact_sum(n, chunk).value();
}

/// The sum of term(0) ... term(n - 1).
template <class Term>
double deterministic_sum(int n, Term term) {
  return deterministic_chunked_sum(n, [&](int first, int last, ExactSum& sum) {
    for (int i = first; i < last; ++i) sum.add(term(i));
  });
}

}  // namespace lsma

// ExactSum against sums known exactly by construction, and against an independent correctly
// rounded summation: Python's math.fsum (Shewchuk's algorithm with a correctly rounded final
// step), run on the same terms written as hexadecimal floats.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "../support/cli_process.hpp"
#include "lsma/core/deterministic_sum.hpp"
#include "lsma/core/exact_sum.hpp"

namespace fs = std::filesystem;
using lsma::ExactSum;

namespace {

double exact_sum(const std::vector<double>& x) {
  ExactSum s;
  for (double t : x) s.add(t);
  return s.value();
}

// The same value, bit for bit (NaN equal to NaN).
void expect_same_bits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " against " << b;
}

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

// Terms with a wide spread of exponents and signs, and much cancellation.
std::vector<double> hard_terms(std::mt19937_64& rng, int n, int exponent_spread, int centre = 0) {
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(centre - exponent_spread, centre + exponent_spread);
  std::bernoulli_distribution negative(0.5);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const double t = std::ldexp(mantissa(rng), exponent(rng));
    x.push_back(negative(rng) ? -t : t);
    if (i % 3 == 0) x.push_back(-x.back() * (1 + 0x1p-40));  // near cancellation
  }
  std::shuffle(x.begin(), x.end(), rng);
  return x;
}

}  // namespace

TEST(ExactSum, GivesTheExactlyRoundedTotalsOfConstructedCases) {
  const double big = 0x1p53, tiny = std::numeric_limits<double>::denorm_min();
  // The naive sum loses these; each total is known exactly.
  expect_same_bits(exact_sum({1e308, 1e308, -1e308}), 1e308, "no intermediate overflow");
  expect_same_bits(exact_sum({1.0, 1e100, 1.0, -1e100}), 2.0, "cancellation of a large pair");
  expect_same_bits(exact_sum({big, 1.0}), big, "a tie rounds to even (down)");
  expect_same_bits(exact_sum({big, 3.0}), big + 4.0, "a tie rounds to even (up)");
  expect_same_bits(exact_sum({big, 1.0, 0x1p-1000}), big + 2.0, "above the tie: up");
  expect_same_bits(exact_sum({big, 1.0, -0x1p-1000}), big, "below the tie: down");
  expect_same_bits(exact_sum({tiny, tiny, tiny, -tiny}), 2 * tiny, "subnormals exactly");
  expect_same_bits(exact_sum({0x1p-1022, -tiny}), 0x1p-1022 - tiny, "the largest subnormal");
  expect_same_bits(exact_sum({-3.5, 1.25}), -2.25, "a negative total");
  expect_same_bits(exact_sum({}), 0.0, "no terms");
  expect_same_bits(exact_sum({0.1, -0.1}), 0.0, "an exact zero");
  const double max = std::numeric_limits<double>::max();
  expect_same_bits(exact_sum({max, max}), std::numeric_limits<double>::infinity(), "overflow");
  expect_same_bits(exact_sum({max, max, -max}), max, "back into range");
  const double inf = std::numeric_limits<double>::infinity();
  expect_same_bits(exact_sum({1.0, inf}), inf, "+inf");
  expect_same_bits(exact_sum({-inf, 1.0}), -inf, "-inf");
  EXPECT_TRUE(std::isnan(exact_sum({inf, -inf})));
  EXPECT_TRUE(std::isnan(exact_sum({1.0, std::numeric_limits<double>::quiet_NaN()})));
}

TEST(ExactSum, EqualsPythonsFsumOnHardSums) {
  const fs::path dir = fs::temp_directory_path() / ("lsma_exact_sum_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::mt19937_64 rng(20261218);
  std::vector<std::vector<double>> cases;
  for (int spread : {4, 60, 600, 1000}) {
    for (int n : {2, 3, 10, 1000, 20000}) cases.push_back(hard_terms(rng, n, spread));
  }
  for (int n : {10, 1000}) cases.push_back(hard_terms(rng, n, 30, -1050));  // subnormals
  // Subnormals and the neighbourhood of the largest double.
  cases.push_back({0x1p-1074, 0x1.8p-1060, -0x1p-1070, 0x1p-1022, -0x1.0000000000001p-1022});
  cases.push_back({0x1.fffffffffffffp1023, -0x1p970, 0x1p969, 0x1p918});
  std::ostringstream text;
  for (const auto& c : cases) {
    for (double t : c) text << hex(t) << ' ';
    text << '\n';
  }
  lsma::test::write_text(dir / "terms.txt", text.str());
  lsma::test::write_text(dir / "fsum.py",
                         "import math, sys\n"
                         "for line in open(sys.argv[1]):\n"
                         "    print(math.fsum(float.fromhex(t) for t in line.split()).hex())\n");
  const auto r = lsma::test::run_program("/usr/bin/python3",
                                         lsma::test::quoted((dir / "fsum.py").string()) + " " +
                                             lsma::test::quoted((dir / "terms.txt").string()),
                                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    ASSERT_TRUE(std::getline(lines, line)) << "fsum printed " << c << " lines";
    const double reference = std::strtod(line.c_str(), nullptr);  // strtod reads hex floats
    expect_same_bits(exact_sum(cases[c]), reference, "case " + std::to_string(c));
  }
  fs::remove_all(dir);
}

TEST(ExactSum, DoesNotDependOnOrderSplitOrMergeOrder) {
  std::mt19937_64 rng(7);
  const std::vector<double> x = hard_terms(rng, 50000, 300);
  const double whole = exact_sum(x);
  std::vector<double> reversed(x.rbegin(), x.rend());
  expect_same_bits(exact_sum(reversed), whole, "reversed");
  // Split into uneven parts (as ranks would hold them), merged in two orders, and through
  // the words an MPI reduction adds.
  std::vector<ExactSum> parts(5);
  for (std::size_t i = 0; i < x.size(); ++i) parts[(i * i + 3 * i) % 5].add(x[i]);
  ExactSum forward, backward;
  for (int p = 0; p < 5; ++p) forward += parts[p];
  for (int p = 4; p >= 0; --p) backward += parts[p];
  expect_same_bits(forward.value(), whole, "merged forward");
  expect_same_bits(backward.value(), whole, "merged backward");
  std::array<std::int64_t, ExactSum::words> reduced{};
  for (auto& p : parts) {
    const auto& w = p.normalized();
    for (int k = 0; k < ExactSum::words; ++k) reduced[k] += w[k];
  }
  expect_same_bits(ExactSum::from_words(reduced.data()).value(), whole, "through the words");
}

TEST(ExactSum, DeterministicSumIsTheExactSumOnAnyThreadCount) {
  std::mt19937_64 rng(11);
  const std::vector<double> x = hard_terms(rng, 100000, 200);
  const double whole = exact_sum(x);
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    expect_same_bits(
        lsma::deterministic_sum(static_cast<int>(x.size()), [&](int i) { return x[i]; }), whole,
        std::to_string(threads) + " threads");
  }
  omp_set_num_threads(1);
}

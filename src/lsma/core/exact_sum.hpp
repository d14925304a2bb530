// A sum of doubles rounded once: the terms are added exactly into a fixed-point integer
// accumulator wide enough for every finite double (a "superaccumulator", as in R. M. Neal,
// "Fast exact summation using small and large superaccumulators", 2015), and the total is
// rounded to the nearest double (ties to even) only when it is read.
//
// Why: integer addition is associative and commutative, so the value depends neither on the
// order of the terms nor on how they are split between threads or MPI ranks, nor on the order
// in which partial sums are merged. One process, any thread count and any rank count give the
// same bits, and each partial sum travels as a few hundred bytes of integers
// (MPI_Allreduce with MPI_INT64_T and MPI_SUM; docs/parallel.md, "Global sums").
//
// Layout: digit k of the accumulator holds the bits of weight 2^(32 k - 1075) ...
// 2^(32 k + 31 - 1075) of the total; the smallest double, 2^-1074, is bit 1 of digit 0. A term
// adds its 53-bit significand to three consecutive digits, each kept in an int64: carries are
// left in place until 2^30 terms have been added (each digit then stays below 2^62), and are
// propagated only then and when the total is read. Non-finite terms are counted apart
// (+inf, -inf, NaN), so that the total is what IEEE addition would give for them.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace lsma {

class ExactSum {
 public:
  /// 67 digits of 32 bits span the doubles' 2^-1075 ... 2^1024 and a sign; three counters of
  /// the non-finite terms follow. The whole array is what MPI reduces.
  static constexpr int digits = 67;
  static constexpr int words = digits + 3;

  void add(double x) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    int exponent = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t significand = bits & ((std::uint64_t{1} << 52) - 1);
    if (exponent == 0x7ff) {  // inf or NaN
      ++w_[significand ? digits + 2 : (bits >> 63) ? digits + 1 : digits];
      return;
    }
    if (exponent == 0) {  // zero or subnormal: significand * 2^-1074
      if (significand == 0) return;
      exponent = 1;
    } else {
      significand |= std::uint64_t{1} << 52;
    }
    // x = significand * 2^(exponent - 1075): its lowest bit is bit `exponent` of the total,
    // bit r of digit k. The 53 bits shifted by r < 32 span three digits.
    const int k = exponent >> 5, r = exponent & 31;
    const std::uint64_t low = significand << r;  // the shifted value's low 64 bits
    const auto hi = static_cast<std::int64_t>((significand >> 32) >> (32 - r));
    const auto lo = static_cast<std::int64_t>(low & 0xffffffffu);
    const auto mid = static_cast<std::int64_t>(low >> 32);
    const std::int64_t sign = -static_cast<std::int64_t>(bits >> 63);  // 0 or -1
    w_[k] += (lo ^ sign) - sign;
    w_[k + 1] += (mid ^ sign) - sign;
    w_[k + 2] += (hi ^ sign) - sign;
    if (++pending_ == carry_interval) normalize();
  }
  /// Merges another partial sum (the same total as adding its terms here).
  ExactSum& operator+=(const ExactSum& other);
  /// The total, rounded to the nearest double, ties to even; +0 for no terms. +-inf if it
  /// exceeds the doubles' range, NaN for a NaN term or both infinities.
  double value() const;

  /// The words as MPI reduces them (after normalize(), so that the sum of up to 2^29 ranks'
  /// words cannot overflow). from_words() takes a reduced array back.
  const std::array<std::int64_t, words>& normalized();
  static ExactSum from_words(const std::int64_t* w);

 private:
  static constexpr std::int64_t carry_interval = std::int64_t{1} << 30;
  void normalize();
  std::array<std::int64_t, words> w_{};
  std::int64_t pending_ = 0;  // terms added since the last carry propagation
};

}  // namespace lsma

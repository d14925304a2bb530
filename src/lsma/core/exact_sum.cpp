#include "lsma/core/exact_sum.hpp"

#include <cmath>
#include <limits>

namespace lsma {

namespace {
constexpr std::int64_t digit_base = std::int64_t{1} << 32;
// GCC's and Clang's 128-bit integer: the rounding reads three 32-bit digits at once.
__extension__ using ExactSumWide = unsigned __int128;
}  // namespace

// Carries move up until every digit but the top one is in [0, 2^32); the top one keeps the
// sign. Arithmetic shifts floor, so negative digits borrow from the next.
void ExactSum::normalize() {
  for (int k = 0; k + 1 < digits; ++k) {
    const std::int64_t carry = w_[k] >> 32;
    w_[k] -= carry * digit_base;
    w_[k + 1] += carry;
  }
  pending_ = 1;  // the normalized digits count as one term's worth each
}

ExactSum& ExactSum::operator+=(const ExactSum& other) {
  if (pending_ + other.pending_ >= carry_interval) {
    normalize();
    ExactSum o = other;
    o.normalize();
    for (int k = 0; k < words; ++k) w_[k] += o.w_[k];
    pending_ = 2;
  } else {
    for (int k = 0; k < words; ++k) w_[k] += other.w_[k];
    pending_ += other.pending_;
  }
  return *this;
}

const std::array<std::int64_t, ExactSum::words>& ExactSum::normalized() {
  normalize();
  return w_;
}

ExactSum ExactSum::from_words(const std::int64_t* w) {
  ExactSum s;
  for (int k = 0; k < words; ++k) s.w_[k] = w[k];
  s.normalize();  // a reduction of many ranks' digits may hold carries
  return s;
}

double ExactSum::value() const {
  const std::int64_t pos_inf = w_[digits], neg_inf = w_[digits + 1], nan = w_[digits + 2];
  if (nan > 0 || (pos_inf > 0 && neg_inf > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (pos_inf > 0) return std::numeric_limits<double>::infinity();
  if (neg_inf > 0) return -std::numeric_limits<double>::infinity();

  ExactSum m = *this;
  m.normalize();
  const bool negative = m.w_[digits - 1] < 0;
  if (negative) {
    for (int k = 0; k < digits; ++k) m.w_[k] = -m.w_[k];
    m.normalize();
  }
  // The magnitude's digits are now all in [0, 2^32) (the top one too: it is below 2^18).
  const auto& d = m.w_;
  int k = digits - 1;
  while (k >= 0 && d[k] == 0) --k;
  if (k < 0) return 0.0;
  auto digit = [&](int j) { return j >= 0 ? static_cast<std::uint64_t>(d[j]) : std::uint64_t{0}; };
  const int top_bit = 32 * k + 63 - std::countl_zero(digit(k));  // weight 2^(top_bit - 1075)
  double magnitude;
  if (top_bit <= 53) {
    // Below 2^-1021: at most 54 bits, the lowest always 0 (terms are multiples of 2^-1074),
    // so the value is a double as it stands (subnormal or the smallest normals).
    const std::uint64_t whole = (digit(1) << 32) | digit(0);
    magnitude = std::ldexp(static_cast<double>(whole), -1075);
  } else {
    // The three highest digits, and whether anything below them is set (sticky bit).
    const ExactSumWide top = (static_cast<ExactSumWide>(digit(k)) << 64) |
                             (static_cast<ExactSumWide>(digit(k - 1)) << 32) | digit(k - 2);
    bool sticky = false;
    for (int j = 0; j < k - 2; ++j) sticky = sticky || d[j] != 0;
    const int base = 32 * (k - 2);  // top's lowest bit is bit `base` of the total
    int shift = (top_bit - base + 1) - 53;
    auto significand = static_cast<std::uint64_t>(top >> shift);
    const ExactSumWide rest = top - (static_cast<ExactSumWide>(significand) << shift);
    const ExactSumWide half = static_cast<ExactSumWide>(1) << (shift - 1);
    if (rest > half || (rest == half && (sticky || (significand & 1)))) ++significand;
    if (significand == (std::uint64_t{1} << 53)) {
      significand >>= 1;
      ++shift;
    }
    magnitude = std::ldexp(static_cast<double>(significand), shift + base - 1075);
  }
  return negative ? -magnitude : magnitude;
}

}  // namespace lsma

#pragma once
// An exact sum of doubles (a small superaccumulator, after Neal 2015, "Fast exact summation using
// small and large superaccumulators"): every finite double is an integer multiple of 2^-1074, so a
// sum of them is an integer in units of 2^-1074, held here in 32-bit chunks, each in a signed 64-bit
// limb. Adding is integer arithmetic, which is associative: the result does not depend on the order
// of the terms nor on how they were split into partial sums (threads, blocks, and MPI ranks: two
// accumulators merge by adding their limbs, so an MPI_Allreduce of the limbs with MPI_SUM gives
// every rank the same bits). value() rounds the exact sum once, to nearest, ties to even.
// The global sums of a run that must not depend on the partition of the particles (issue 53:
// powers, loads, mass) are formed with it.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sloshsph {

class ExactSum {
  __extension__ typedef unsigned __int128 u128; // GCC and clang: the rounding of value() only

 public:
  static constexpr int chunk_bits = 32;
  // Limb k holds (a multiple of) 2^(32 k - 1074). A double's 53-bit significand, shifted by at most
  // 31 bits within its lowest limb, spans three limbs; the largest double reaches limb 64.
  static constexpr int n_limbs = 67;

  void add(double x) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    const int e = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
    if (e == 0x7ff) { // inf or nan: kept apart, combined as a plain double sum would combine them
      special_ += x;
      has_special_ = true;
      return;
    }
    if (m == 0 && e == 0) return; // +-0
    int shift;                    // x = m 2^(shift - 1074)
    if (e == 0) {
      shift = 0; // subnormal
    } else {
      m |= std::uint64_t{1} << 52;
      shift = e - 1;
    }
    const int k = shift / chunk_bits, s = shift % chunk_bits;
    // m 2^s (at most 84 bits) in three 32-bit chunks.
    const std::uint64_t lo = m << s, hi = s ? m >> (64 - s) : 0;
    const auto c0 = static_cast<std::int64_t>(lo & 0xffffffffu);
    const auto c1 = static_cast<std::int64_t>(lo >> 32);
    const auto c2 = static_cast<std::int64_t>(hi);
    if (bits >> 63) {
      limb_[k] -= c0;
      limb_[k + 1] -= c1;
      limb_[k + 2] -= c2;
    } else {
      limb_[k] += c0;
      limb_[k + 1] += c1;
      limb_[k + 2] += c2;
    }
    // Each limb moves by less than 2^32 per add: carry before 2^30 adds could overflow 2^62.
    if (++adds_ == max_adds) normalise();
  }

  ExactSum& operator+=(double x) {
    add(x);
    return *this;
  }

  // The sum of both (integer addition of the limbs: exact, associative, commutative).
  void merge(const ExactSum& o) {
    normalise();
    ExactSum b = o;
    b.normalise();
    for (int k = 0; k < n_limbs; ++k) limb_[k] += b.limb_[k];
    special_ += o.special_;
    has_special_ = has_special_ || o.has_special_;
    normalise();
  }

  // The exact sum rounded to the nearest double, ties to even (inf beyond the largest double).
  double value() const {
    if (has_special_) return special_; // nan or inf: as any order of plain additions gives
    ExactSum c = *this;
    c.normalise();
    // Now limbs 0..n-2 are in [0, 2^32) and the last one carries the sign.
    const bool negative = c.limb_[n_limbs - 1] < 0;
    if (negative)
      for (auto& l : c.limb_) l = -l;
    if (negative) c.normalise();
    // Magnitude in 32-bit chunks; find the highest non-zero one.
    int top = n_limbs - 1;
    while (top >= 0 && c.limb_[top] == 0) --top;
    if (top < 0) return 0.0;
    if (top == n_limbs - 1) // 2^1038 or more
      return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    // The top 96 bits (three chunks) and a sticky bit for everything below.
    u128 w = 0;
    for (int k = top; k > top - 3; --k) w = (w << 32) | static_cast<std::uint64_t>(k >= 0 ? c.limb_[k] : 0);
    bool sticky = false;
    for (int k = top - 3; k >= 0; --k) sticky = sticky || c.limb_[k] != 0;
    // w holds the chunks top, top-1, top-2: its lowest bit is 2^(32 (top - 2) - 1074).
    const int width = 128 - clz128(w);            // significant bits in w
    const int drop = width > 53 ? width - 53 : 0; // bits below the double's last place
    std::uint64_t mant;
    if (drop > 0) {
      const u128 rest = w & ((static_cast<u128>(1) << drop) - 1);
      const u128 half = static_cast<u128>(1) << (drop - 1);
      mant = static_cast<std::uint64_t>(w >> drop);
      const bool above = rest > half || (rest == half && sticky);
      const bool tie = rest == half && !sticky;
      if (above || (tie && (mant & 1))) ++mant; // may reach 2^53: still exact for ldexp
    } else {
      mant = static_cast<std::uint64_t>(w); // at most 53 bits: exact (sticky is then false)
    }
    // Fewer than 53 significant bits happen only below 2^-1021, where every multiple of 2^-1074
    // is a double: the ldexp below is exact, or overflows to inf.
    const int exponent = 32 * (top - 2) - 1074 + drop;
    const double r = std::ldexp(static_cast<double>(mant), exponent);
    return negative ? -r : r;
  }

  // The limbs, for a reduction across processes (MPI_Allreduce with MPI_INT64_T, MPI_SUM, after
  // normalise(); the non-finite part goes separately).
  std::array<std::int64_t, n_limbs>& limbs() { return limb_; }

  // The sum of the non-finite terms (inf or nan), 0 when there were none.
  double non_finite() const { return has_special_ ? special_ : 0.0; }

  // Carries propagated: limbs 0..n-2 in [0, 2^32), the sign in the last one.
  void normalise() {
    for (int k = 0; k < n_limbs - 1; ++k) {
      const std::int64_t carry = limb_[k] >> chunk_bits; // floor division by 2^32
      limb_[k] -= carry * (std::int64_t{1} << chunk_bits);
      limb_[k + 1] += carry;
    }
    adds_ = 0;
  }

 private:
  static constexpr std::uint64_t max_adds = std::uint64_t{1} << 29;
  static int clz128(u128 w) {
    const auto hi = static_cast<std::uint64_t>(w >> 64), lo = static_cast<std::uint64_t>(w);
    return hi ? std::countl_zero(hi) : 64 + std::countl_zero(lo);
  }
  std::array<std::int64_t, n_limbs> limb_{};
  std::uint64_t adds_ = 0;
  double special_ = 0;
  bool has_special_ = false;
};

} // namespace sloshsph

// The exact sum (parallel/exact_sum.hpp): the same bits whatever the order and the split of the
// terms, and the exact sum rounded once.
#include "parallel/exact_sum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace sloshsph {
namespace {

double exact(const std::vector<double>& x) {
  ExactSum s;
  for (double v : x) s.add(v);
  return s.value();
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(ExactSum, CancellationThatPlainSumsLose) {
  EXPECT_EQ(exact({1e100, 1.0, -1e100}), 1.0);
  EXPECT_EQ(exact({1.0, 1e100, 1.0, -1e100}), 2.0);
  // The doubles nearest 0.1, 0.2 and 0.3 sum exactly to 2^-55 (Python:
  // Fraction(0.1) + Fraction(0.2) - Fraction(0.3)); plainly, 0.1 + 0.2 - 0.3 gives 2^-54.
  EXPECT_EQ(exact({0.1, 0.2, -0.3}), std::ldexp(1.0, -55));
  EXPECT_EQ(exact({-0.3, 0.2, 0.1}), std::ldexp(1.0, -55));
  const double big = std::numeric_limits<double>::max();
  EXPECT_EQ(exact({big, big, -big}), big); // a plain sum overflows to inf on the way
  EXPECT_EQ(exact({big, big}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact({-big, -big}), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact({}), 0.0);
  EXPECT_EQ(exact({0.0, -0.0}), 0.0);
}

TEST(ExactSum, RoundsOnceToNearestTiesToEven) {
  const double two53 = std::ldexp(1.0, 53);
  EXPECT_EQ(exact({two53, 1.0}), two53);                             // tie: to even
  EXPECT_EQ(exact({two53, 3.0}), two53 + 4.0);                       // tie: to even
  EXPECT_EQ(exact({two53, 1.0, std::ldexp(1.0, -30)}), two53 + 2.0); // above the tie
  EXPECT_EQ(exact({two53, 1.0, -std::ldexp(1.0, -30)}), two53);      // below the tie
  EXPECT_EQ(exact({-two53, -1.0, -std::ldexp(1.0, -1000)}), -(two53 + 2.0));
  // A sticky bit far below the three top chunks still breaks the tie.
  EXPECT_EQ(exact({two53, 1.0, std::numeric_limits<double>::denorm_min()}), two53 + 2.0);
  // Subnormals are exact.
  const double d = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(exact({d, d, d}), 3 * d);
  EXPECT_EQ(exact({std::numeric_limits<double>::min(), -d}), std::numeric_limits<double>::min() - d);
}

TEST(ExactSum, NonFiniteTermsGiveWhatPlainSumsGive) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(exact({1.0, inf, 2.0}), inf);
  EXPECT_TRUE(std::isnan(exact({inf, -inf})));
  EXPECT_TRUE(std::isnan(exact({1.0, std::nan("")})));
}

// Many terms of one value: the exact sum is n x, whose correctly rounded value is the product
// rounded once, fl(n * x). 3 million adds pass the accumulator's periodic carry.
TEST(ExactSum, ManyTermsMatchTheRoundedProduct) {
  for (const double x : {std::nextafter(1.0, 2.0), 0.1, -7.3e-200, 1.0e300 / 3.0}) {
    const std::size_t n = 3'000'000;
    ExactSum s;
    for (std::size_t k = 0; k < n; ++k) s.add(x);
    EXPECT_EQ(bits(s.value()), bits(static_cast<double>(n) * x)) << x;
  }
}

// The same bits for any order of the terms and any split into partial sums merged in any order
// (threads, blocks, MPI ranks), with terms over 600 decades and both signs.
TEST(ExactSum, TheSameBitsForAnyOrderAndAnySplit) {
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-300, 300);
  std::vector<double> x(20000);
  for (double& v : x) v = std::ldexp(mant(gen), expo(gen));
  const double ref = exact(x);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(x.begin(), x.end(), gen);
    const int parts = 1 + trial % 7;
    std::vector<ExactSum> partial(static_cast<std::size_t>(parts));
    for (std::size_t k = 0; k < x.size(); ++k) partial[(k * 7919) % partial.size()].add(x[k]);
    std::shuffle(partial.begin(), partial.end(), gen);
    ExactSum total;
    for (const ExactSum& p : partial) total.merge(p);
    ASSERT_EQ(bits(total.value()), bits(ref)) << "trial " << trial;
  }
  // And the value is the sum: within a few ulps of the largest term of a long-double sum of the
  // sorted terms (a check of the scale, not of the rounding: the tests above check that).
  std::sort(x.begin(), x.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  long double ld = 0;
  for (double v : x) ld += v;
  EXPECT_NEAR(ref, static_cast<double>(ld), 1e-15 * std::abs(ref) + 1e-300);
}

// Limbs merged by integer addition, as an MPI_Allreduce of them would: the same as one accumulator.
TEST(ExactSum, LimbsAddAsIntegers) {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> nd(0.0, 1e3);
  ExactSum a, b, all;
  for (int k = 0; k < 5000; ++k) {
    const double v = nd(gen);
    ((k % 3) ? a : b).add(v);
    all.add(v);
  }
  a.normalise();
  b.normalise();
  ExactSum sum;
  for (int k = 0; k < ExactSum::n_limbs; ++k) sum.limbs()[k] = a.limbs()[k] + b.limbs()[k];
  EXPECT_EQ(bits(sum.value()), bits(all.value()));
}

} // namespace
} // namespace sloshsph

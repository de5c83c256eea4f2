// Cell-list neighbour search (src/neighbours/neighbour_list.hpp): the same neighbours as brute
// force for every query particle, in the documented deterministic order, whatever the thread count.
#include "neighbours/neighbour_list.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iomanip>
#include <random>
#include <vector>

namespace sloshsph {
namespace {

template <class T> class NeighbourListTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
};
TYPED_TEST_SUITE(NeighbourListTest, test::Dims);

// Brute force with the list's own criterion: j != i and |r_j - r_i|^2 < radius^2.
template <int Dim>
std::vector<std::vector<unsigned>> brute_force(const std::vector<Vec<Dim>>& pos, std::size_t n_query, double radius) {
  std::vector<std::vector<unsigned>> out(n_query);
  for (std::size_t i = 0; i < n_query; ++i)
    for (std::size_t j = 0; j < pos.size(); ++j)
      if (j != i && (pos[j] - pos[i]).squaredNorm() < radius * radius) out[i].push_back(static_cast<unsigned>(j));
  return out;
}

template <int Dim> std::vector<unsigned> row(const NeighbourList<Dim>& nl, std::size_t i) {
  std::vector<unsigned> v;
  NeighbourRow r = nl.row(i);
  for (unsigned j; r.next(j);) v.push_back(j);
  return v;
}

// Checks one build against brute force: same set per query, no duplicates, documented order.
template <int Dim>
void expect_matches_brute_force(const std::vector<Vec<Dim>>& pos, std::size_t n_query, double radius) {
  NeighbourList<Dim> nl;
  nl.build(pos, n_query, radius);
  ASSERT_EQ(nl.n_query(), n_query);
  EXPECT_DOUBLE_EQ(nl.radius(), radius);
  const auto bf = brute_force<Dim>(pos, n_query, radius);
  std::size_t total = 0;
  for (std::size_t i = 0; i < n_query; ++i) {
    auto got = row(nl, i);
    EXPECT_EQ(nl.count(i), got.size());
    total += got.size();
    // Rows in increasing index, no duplicates: the documented order, independent of the build.
    EXPECT_TRUE(std::adjacent_find(got.begin(), got.end(), std::greater_equal<unsigned>()) == got.end())
        << "row of " << i << " not strictly increasing";
    EXPECT_EQ(got, bf[i]) << "query " << i << " set mismatch";
  }
  EXPECT_EQ(nl.total(), total);
}

template <int Dim> void expect_identical(const NeighbourList<Dim>& a, const NeighbourList<Dim>& b) {
  ASSERT_EQ(a.n_query(), b.n_query());
  ASSERT_EQ(a.total(), b.total());
  for (std::size_t i = 0; i < a.n_query(); ++i) {
    ASSERT_EQ(a.offsets()[i + 1], b.offsets()[i + 1]) << "row " << i;
    ASSERT_EQ(row(a, i), row(b, i)) << "row " << i;
  }
}

template <int Dim>
std::vector<Vec<Dim>> random_points(std::size_t n, const Vec<Dim>& lo, const Vec<Dim>& hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<Dim>> pts(n);
  for (auto& x : pts)
    for (int a = 0; a < Dim; ++a) x[a] = lo[a] + (hi[a] - lo[a]) * u(gen);
  return pts;
}

TYPED_TEST(NeighbourListTest, RandomPointsMatchBruteForce) {
  constexpr int Dim = TestFixture::Dim;
  const std::size_t n = Dim == 2 ? 1500 : 2500;
  const auto pos = random_points<Dim>(n, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 12345);
  const double radius = Dim == 2 ? 0.06 : 0.13;
  // Query range smaller than the set, as with ghosts after the owned range.
  expect_matches_brute_force<Dim>(pos, n * 2 / 3, radius);
  expect_matches_brute_force<Dim>(pos, n, radius);
}

TYPED_TEST(NeighbourListTest, OffsetAnisotropicBoxMatchesBruteForce) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> lo, hi;
  for (int a = 0; a < Dim; ++a) {
    lo[a] = -3.7 + 5.1 * a;
    hi[a] = lo[a] + 0.05 + 0.4 * a; // a thin slab along x, longer along the other axes
  }
  const auto pos = random_points<Dim>(1200, lo, hi, 99);
  expect_matches_brute_force<Dim>(pos, 700, 0.031);
}

TYPED_TEST(NeighbourListTest, GhostRangeNeighboursAreListed) {
  constexpr int Dim = TestFixture::Dim;
  // Owned points in [0,1]^Dim, "ghosts" mirrored below z = 0: every owned point near z = 0
  // must see its own image, which lives in the range [n_query, n).
  auto pos = random_points<Dim>(600, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 5);
  const std::size_t n_owned = pos.size();
  const double radius = 0.15;
  for (std::size_t i = 0; i < n_owned; ++i) {
    if (pos[i][Dim - 1] < radius / 2) {
      Vec<Dim> g = pos[i];
      g[Dim - 1] = -g[Dim - 1];
      pos.push_back(g);
    }
  }
  ASSERT_GT(pos.size(), n_owned);
  expect_matches_brute_force<Dim>(pos, n_owned, radius);
  NeighbourList<Dim> nl;
  nl.build(pos, n_owned, radius);
  std::size_t g = n_owned;
  for (std::size_t i = 0; i < n_owned; ++i) {
    if (pos[i][Dim - 1] >= radius / 2) continue;
    const auto r = row(nl, i);
    EXPECT_NE(std::find(r.begin(), r.end(), static_cast<unsigned>(g)), r.end()) << "image of " << i;
    ++g;
  }
}

TYPED_TEST(NeighbourListTest, LatticeWithPointsOnCellBoundaries) {
  constexpr int Dim = TestFixture::Dim;
  // Spacing radius / 4 (as l = 4 dr) and radius: many points sit exactly on cell faces, many
  // pairs at exactly the radius (excluded: strict inequality) or at multiples of the spacing.
  for (double radius : {0.5, 0.25, 0.1, 4e-3}) {
    for (double spacing : {radius / 4, radius, radius / 3}) {
      std::vector<Vec<Dim>> pos;
      const int n = Dim == 2 ? 16 : 9;
      std::array<int, 3> k{0, 0, 0};
      for (k[0] = 0; k[0] < n; ++k[0])
        for (k[1] = 0; k[1] < n; ++k[1])
          for (k[2] = 0; k[2] < (Dim == 3 ? n : 1); ++k[2]) {
            Vec<Dim> x;
            for (int a = 0; a < Dim; ++a) x[a] = k[a] * spacing;
            pos.push_back(x);
          }
      SCOPED_TRACE(::testing::Message() << "radius " << radius << " spacing " << spacing);
      expect_matches_brute_force<Dim>(pos, pos.size() / 2, radius);
    }
  }
}

TYPED_TEST(NeighbourListTest, OnePoint) {
  constexpr int Dim = TestFixture::Dim;
  const std::vector<Vec<Dim>> pos = {Vec<Dim>::Constant(0.3)};
  NeighbourList<Dim> nl;
  nl.build(pos, 1, 0.1);
  ASSERT_EQ(nl.n_query(), 1u);
  EXPECT_EQ(nl.count(0), 0u);
  EXPECT_EQ(nl.total(), 0u);
}

TYPED_TEST(NeighbourListTest, EmptySetAndEmptyQueryRange) {
  constexpr int Dim = TestFixture::Dim;
  NeighbourList<Dim> nl;
  nl.build({}, 0, 0.1);
  EXPECT_EQ(nl.n_query(), 0u);
  EXPECT_EQ(nl.total(), 0u);
  const auto pos = random_points<Dim>(50, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 3);
  nl.build(pos, 0, 0.3);
  EXPECT_EQ(nl.n_query(), 0u);
  EXPECT_EQ(nl.total(), 0u);
}

TYPED_TEST(NeighbourListTest, AllPointsInOneCell) {
  constexpr int Dim = TestFixture::Dim;
  const auto pos = random_points<Dim>(40, Vec<Dim>::Zero(), Vec<Dim>::Constant(0.1), 77);
  const double radius = 1.0; // larger than the box diagonal: one cell, every pair a neighbour
  expect_matches_brute_force<Dim>(pos, pos.size(), radius);
  NeighbourList<Dim> nl;
  nl.build(pos, pos.size(), radius);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_EQ(nl.count(i), pos.size() - 1);
    // One cell: the order is the particle index.
    const auto r = row(nl, i);
    EXPECT_TRUE(std::is_sorted(r.begin(), r.end()));
  }
}

TYPED_TEST(NeighbourListTest, IsSymmetricInsideTheQueryRange) {
  constexpr int Dim = TestFixture::Dim;
  auto pos = random_points<Dim>(800, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 11);
  // Add a few coincident points: whatever the list does with them, it must be symmetric.
  for (int c = 0; c < 5; ++c) pos.push_back(pos[static_cast<std::size_t>(c * 17)]);
  const double radius = Dim == 2 ? 0.08 : 0.17;
  NeighbourList<Dim> nl;
  nl.build(pos, pos.size(), radius);
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (const unsigned j : row(nl, i)) {
      const auto r = row(nl, j);
      EXPECT_NE(std::find(r.begin(), r.end(), static_cast<unsigned>(i)), r.end()) << i << " -> " << j;
    }
}

TYPED_TEST(NeighbourListTest, DeterministicAcrossBuildsAndThreadCounts) {
  constexpr int Dim = TestFixture::Dim;
  const auto pos = random_points<Dim>(3000, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 2024);
  const double radius = Dim == 2 ? 0.05 : 0.11;
  const int threads = omp_get_max_threads();
  NeighbourList<Dim> a, b, c;
  a.build(pos, 2000, radius);
  b.build(pos, 2000, radius);
  expect_identical(a, b);
  omp_set_num_threads(1);
  c.build(pos, 2000, radius);
  omp_set_num_threads(std::max(threads, 3));
  NeighbourList<Dim> d;
  d.build(pos, 2000, radius);
  omp_set_num_threads(threads);
  expect_identical(a, c);
  expect_identical(a, d);
  // Rebuilding an existing list (smaller, then larger) gives the same result as a fresh one.
  a.build(pos, 10, radius);
  a.build(pos, 2000, radius);
  expect_identical(a, b);
}

TYPED_TEST(NeighbourListTest, StrayFarPointDoesNotHideNeighbours) {
  constexpr int Dim = TestFixture::Dim;
  auto pos = random_points<Dim>(300, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 8);
  pos.push_back(Vec<Dim>::Constant(-7.5)); // a particle far away stretches the grid
  expect_matches_brute_force<Dim>(pos, pos.size(), 0.2);
}

// Pairs whose distance is a few ulps below the radius, straddling cell faces of a grid whose
// origin is not 0: the rounding of (x - lo) / radius may put them two cells apart. The contract
// ("every j with |r_j - r_i| < radius") still lists them.
TYPED_TEST(NeighbourListTest, NearRadiusPairsAcrossCellFaces) {
  constexpr int Dim = TestFixture::Dim;
  const double lo = -0.3712345;
  int mismatches = 0, pairs = 0;
  ::testing::Message first;
  for (double radius : {0.1, 0.3, 2.7e-3}) {
    for (int k = 0; k < 60; ++k) {
      double xi = lo + (k + 1) * radius;
      for (int s = 0; s < 3; ++s) xi = std::nextafter(xi, -1e9);
      double xj = xi + radius;
      for (int t = 0; t < 3; ++t) {
        xj = std::nextafter(xj, -1e9);
        Vec<Dim> a = Vec<Dim>::Zero(), b = Vec<Dim>::Zero(), c = Vec<Dim>::Zero(), d = Vec<Dim>::Zero();
        a[0] = lo;
        b[0] = xi;
        c[0] = xj;
        d[0] = lo + 70 * radius;
        const std::vector<Vec<Dim>> pos = {a, b, c, d};
        const bool neighbours = (c - b).squaredNorm() < radius * radius;
        if (!neighbours) continue;
        ++pairs;
        NeighbourList<Dim> nl;
        nl.build(pos, pos.size(), radius);
        const auto r = row(nl, 1);
        if (std::find(r.begin(), r.end(), 2u) == r.end() && mismatches++ == 0)
          first << std::setprecision(17) << "first missed pair: radius " << radius << ", x_i " << xi << ", x_j " << xj
                << ", bounding-box minimum " << lo << ", |x_j - x_i| / radius - 1 = " << (xj - xi) / radius - 1;
      }
    }
  }
  ASSERT_GT(pairs, 0);
  EXPECT_EQ(mismatches, 0) << "of " << pairs << " pairs closer than the radius; " << first;
}

// With a skin the list holds every pair within radius + skin, and stays valid while no query
// point has moved half the skin: then no pair can have come within the radius unlisted.
TYPED_TEST(NeighbourListTest, SkinListsTheWiderShellAndKnowsWhenItIsStale) {
  constexpr int Dim = TestFixture::Dim;
  auto pos = random_points<Dim>(1500, Vec<Dim>::Zero(), Vec<Dim>::Ones(), 77);
  const double radius = Dim == 2 ? 0.05 : 0.11, skin = 0.2 * radius;
  NeighbourList<Dim> nl;
  nl.build(pos, 1000, radius, skin);
  EXPECT_DOUBLE_EQ(nl.radius(), radius);
  const auto bf = brute_force<Dim>(pos, 1000, radius + skin);
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(row(nl, i), bf[i]) << "query " << i;
  EXPECT_TRUE(nl.valid(pos, 1000));
  auto moved = pos;
  moved[7][0] += 0.49 * skin; // under half the skin
  moved[1200][0] += 5 * skin; // beyond the query range: its own images are the caller's business
  EXPECT_TRUE(nl.valid(moved, 1000));
  moved[999][Dim - 1] -= 0.51 * skin;
  EXPECT_FALSE(nl.valid(moved, 1000));
  EXPECT_FALSE(nl.valid(pos, 999)); // another query range
  auto more = pos;
  more.push_back(Vec<Dim>::Zero());
  EXPECT_FALSE(nl.valid(more, 1000)); // another point set
  nl.invalidate();
  EXPECT_FALSE(nl.valid(pos, 1000));
  NeighbourList<Dim> no_skin;
  no_skin.build(pos, 1000, radius);
  EXPECT_FALSE(no_skin.valid(pos, 1000)); // without a skin a list serves one evaluation only
}

// Rows follow the points' keys (ties by index), and a relabelling of the points that carries their
// keys gives the same rows, neighbour for neighbour: what makes the rows of an MPI rank, whose local
// indices differ from one process's, the same sequences of particles.
TYPED_TEST(NeighbourListTest, RowsFollowTheKeysWhateverTheIndices) {
  constexpr int Dim = TestFixture::Dim;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = 600, n_query = 400;
  std::vector<Vec<Dim>> pos(n);
  for (auto& x : pos)
    for (int a = 0; a < Dim; ++a) x[a] = U(rng);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = i % 7 == 0 ? 42 : (std::uint64_t{rng()} << 20) | i; // ties at 42
  const double radius = Dim == 2 ? 0.08 : 0.15;
  NeighbourList<Dim> nl;
  nl.build(pos, n_query, radius, 0.0, key.data());
  const auto bf = brute_force<Dim>(pos, n_query, radius);
  for (std::size_t i = 0; i < n_query; ++i) {
    std::vector<unsigned> want = bf[i];
    std::sort(want.begin(), want.end(),
              [&](unsigned a, unsigned b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
    ASSERT_EQ(row(nl, i), want) << "query " << i;
  }
  // The query points relabelled among themselves and the rest among themselves (the query range
  // stays first), keys carried, ties gone (a tie-break by index would follow the labels).
  for (std::size_t i = 0; i < n; ++i) key[i] = (key[i] & ~std::uint64_t{0xfffff}) | i;
  std::vector<std::size_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.begin() + n_query, rng);
  std::shuffle(perm.begin() + n_query, perm.end(), rng);
  std::vector<Vec<Dim>> pos2(n);
  std::vector<std::uint64_t> key2(n);
  for (std::size_t k = 0; k < n; ++k) {
    pos2[k] = pos[perm[k]];
    key2[k] = key[perm[k]];
  }
  NeighbourList<Dim> a, b;
  a.build(pos, n_query, radius, 0.0, key.data());
  b.build(pos2, n_query, radius, 0.0, key2.data());
  for (std::size_t k = 0; k < n_query; ++k) {
    std::vector<std::uint64_t> ra, rb;
    for (unsigned j : row(a, perm[k])) ra.push_back(key[j]);
    for (unsigned j : row(b, k)) rb.push_back(key2[j]);
    ASSERT_EQ(ra, rb) << "query " << k;
  }
}

// The steps round-trip at every length of their encoding (1 to 5 bytes), and a row of indices in
// any order (steps forward and back, as rows in key order take with a halo) decodes to itself.
TEST(NeighbourRowCodec, StepsOfEveryLengthRoundTrip) {
  const std::vector<unsigned> codes = {0u,       1u,       127u,       128u,       16383u,     16384u,
                                       2097151u, 2097152u, 268435455u, 268435456u, 4294967295u};
  const std::vector<std::size_t> bytes = {1, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5};
  for (std::size_t k = 0; k < codes.size(); ++k) EXPECT_EQ(gap_bytes(codes[k]), bytes[k]) << codes[k];
  // Forward steps of up to 127 take one byte; a step back is a large step modulo 2^32.
  EXPECT_EQ(gap(10u, 10u), 0u);
  EXPECT_EQ(gap(10u, 137u), 127u);
  EXPECT_EQ(gap_bytes(gap(0u, 127u)), 1u);
  EXPECT_EQ(gap_bytes(gap(0u, 128u)), 2u);
  EXPECT_EQ(gap_bytes(gap(10u, 9u)), 5u);
  // Steps of every length, both ways, up to the largest index (2^31 - 1).
  const std::vector<unsigned> row = {0u, 127u,       5u,          255u, 16638u, 40u,  33022u,     2130174u,
                                     3u, 270565630u, 2147483647u, 0u,   1000u,  999u, 2147483647u};
  std::vector<std::uint8_t> buf(128);
  std::uint8_t* p = buf.data();
  unsigned last = 0;
  for (unsigned j : row) {
    p = put_gap(p, gap(last, j));
    last = j;
  }
  NeighbourRow r(buf.data(), p);
  std::vector<unsigned> got;
  for (unsigned j; r.next(j);) got.push_back(j);
  EXPECT_EQ(got, row);
  for (unsigned c : codes) { // each alone: the step c from 0
    std::uint8_t one[8];
    std::uint8_t* e = put_gap(one, c);
    EXPECT_EQ(static_cast<std::size_t>(e - one), gap_bytes(c));
    NeighbourRow s(one, e);
    unsigned j = 0;
    ASSERT_TRUE(s.next(j));
    EXPECT_EQ(j, c);
    EXPECT_FALSE(s.next(j));
  }
}

} // namespace
} // namespace sloshsph

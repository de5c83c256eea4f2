// Opaque plates (neighbours/plate_view.hpp, issue 55): which pairs a baffle lets interact, on
// points placed by hand about a plate 0.4 <= x <= 0.6 open below z = 0.2 (an opening from the
// floor, so open below it too), and on random pairs for the symmetry the pair forces need.
#include "neighbours/plate_view.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace sloshsph;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// One plate in 2D (x, z); particles [0, 4) fluid, [4, ...) wall particles with labels.
struct OnePlate {
  std::vector<double> x0{0.4}, x1{0.6}, lo{0.0, -inf}, hi{0.0, 0.2};
  std::vector<std::int8_t> labels;
  PlateView<2> view(bool open = true) {
    if (!open) lo[1] = hi[1] = 0.0;
    return {1, x0.data(), x1.data(), lo.data(), hi.data(), 4, labels.data(), 1.0};
  }
};

bool sees(const PlateView<2>& v, std::array<double, 2> a, std::size_t i, std::array<double, 2> b, std::size_t j) {
  const bool ij = v.visible(a.data(), i, b.data(), j), ji = v.visible(b.data(), j, a.data(), i);
  EXPECT_EQ(ij, ji) << "not symmetric: (" << a[0] << ", " << a[1] << ") - (" << b[0] << ", " << b[1] << ")";
  return ij;
}

} // namespace

TEST(PlateView, LiquidOnTheTwoSidesMeetsOnlyThroughTheOpening) {
  OnePlate plate;
  const PlateView<2> v = plate.view();
  EXPECT_FALSE(sees(v, {0.35, 0.5}, 0, {0.65, 0.5}, 1));  // across the plate
  EXPECT_TRUE(sees(v, {0.35, 0.1}, 0, {0.65, 0.1}, 1));   // through the opening
  EXPECT_FALSE(sees(v, {0.35, 0.1}, 0, {0.65, 0.35}, 1)); // crossing at z = 0.225: on the plate
  EXPECT_TRUE(sees(v, {0.35, 0.1}, 0, {0.65, 0.25}, 1));  // crossing at z = 0.175: in the opening
  EXPECT_TRUE(sees(v, {0.5, 0.1}, 0, {0.35, 0.5}, 1));    // in the opening: seen from both sides
  EXPECT_TRUE(sees(v, {0.5, 0.1}, 0, {0.65, 0.5}, 1));
  EXPECT_TRUE(sees(v, {0.1, 0.5}, 0, {0.38, 0.5}, 1)); // on one side
  const PlateView<2> closed = plate.view(false);
  EXPECT_FALSE(sees(closed, {0.35, 0.1}, 0, {0.65, 0.1}, 1));
  EXPECT_TRUE(sees(closed, {0.35, 0.1}, 0, {0.38, 0.9}, 1));
}

TEST(PlateView, AnOpeningFromTheFloorIsOpenBelowIt) {
  OnePlate plate;
  plate.labels = {0}; // wall particle 4: the floor's, unlabelled
  // Fluid at the floor and the floor's particle across the plate: through the opening, even
  // where the segment crosses the mid-plane below z = 0; not through a closed plate.
  EXPECT_TRUE(sees(plate.view(), {0.35, 0.02}, 0, {0.65, -0.05}, 4));
  EXPECT_FALSE(sees(plate.view(false), {0.35, 0.02}, 0, {0.65, -0.05}, 4));
}

TEST(PlateView, EachSidesWallParticlesAreSeenFromThatSideOnly) {
  OnePlate plate;
  // 4: the low side's particle in the plate; 5: the high side's at the same place; 6: the low
  // face's layer past the far face; 7: the high face's past the low face.
  plate.labels = {-1, 1, -1, 1};
  const PlateView<2> v = plate.view();
  EXPECT_TRUE(sees(v, {0.35, 0.5}, 0, {0.45, 0.5}, 4));
  EXPECT_FALSE(sees(v, {0.35, 0.5}, 0, {0.45, 0.5}, 5));
  EXPECT_FALSE(sees(v, {0.65, 0.5}, 0, {0.55, 0.5}, 4));
  EXPECT_TRUE(sees(v, {0.65, 0.5}, 0, {0.55, 0.5}, 5));
  // The liquid in the opening, below the plate's particles: its own side's, by where it is.
  EXPECT_TRUE(sees(v, {0.45, 0.15}, 0, {0.55, 0.25}, 4));
  EXPECT_FALSE(sees(v, {0.45, 0.15}, 0, {0.55, 0.25}, 5));
  EXPECT_TRUE(sees(v, {0.55, 0.15}, 0, {0.55, 0.25}, 5));
  // A layer past the far face: where the line of sight meets the plate, not through the opening
  // (there the high side's liquid is).
  EXPECT_TRUE(sees(v, {0.35, 0.5}, 0, {0.65, 0.5}, 6));
  EXPECT_FALSE(sees(v, {0.35, 0.1}, 0, {0.65, 0.25}, 6)); // crossing at z = 0.175
  EXPECT_TRUE(sees(v, {0.35, 0.1}, 0, {0.65, 0.35}, 6));  // crossing at z = 0.225
  EXPECT_FALSE(sees(v, {0.65, 0.5}, 0, {0.66, 0.5}, 6));  // never from the other side
  EXPECT_TRUE(sees(v, {0.65, 0.5}, 0, {0.35, 0.5}, 7));
  EXPECT_FALSE(sees(v, {0.35, 0.5}, 0, {0.34, 0.5}, 7));
}

// Random pairs about a plate with an opening in 3D: the answer does not depend on the order.
TEST(PlateView, SymmetricToTheBit) {
  std::vector<double> x0{0.4}, x1{0.43}, lo{0.0, 0.2, -inf}, hi{0.0, 0.7, 0.3};
  std::vector<std::int8_t> labels{0, -1, 1, -1, 1};
  const PlateView<3> v{1, x0.data(), x1.data(), lo.data(), hi.data(), 10, labels.data(), 1.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.3, 0.55);
  int seen = 0, hidden = 0;
  for (int k = 0; k < 20000; ++k) {
    const double a[3] = {u(rng), 2 * u(rng) - 0.3, u(rng) - 0.1}, b[3] = {u(rng), 2 * u(rng) - 0.3, u(rng) - 0.1};
    const std::size_t i = static_cast<std::size_t>(k % 10), j = 10 + static_cast<std::size_t>(k % 5);
    const bool fluid_pair = v.visible(a, i, b, i + 1), wall_pair = v.visible(a, i, b, j);
    ASSERT_EQ(fluid_pair, v.visible(b, i + 1, a, i));
    ASSERT_EQ(wall_pair, v.visible(b, j, a, i));
    (fluid_pair ? seen : hidden) += 1;
  }
  EXPECT_GT(seen, 1000);
  EXPECT_GT(hidden, 1000);
}

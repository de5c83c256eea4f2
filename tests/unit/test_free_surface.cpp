// The free-surface treatment of the shifting velocity (src/scheme/delta_les_sph.cpp, surface
// pass; docs/equations.md, eq. 9): in the free-surface region (a particle with a free-surface
// particle within its support) the normal component of du is removed whatever its sign, a
// particle without a defined normal and one with lambda < fs_lambda_freeze get du = 0; outside
// the region du is untouched unless fs_freeze_outside. The earlier rule (fs_keep_inward, a
// diagnostic) is the control: it keeps an inward du, so the invariants below must fail with it.
#include "boundary/walls.hpp"
#include "scheme/delta_les_sph.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <vector>

namespace sloshsph {
namespace {

template <class T> class FreeSurfaceTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  static constexpr int z = z_axis<Dim>;

  FreeSurfaceTest() : cfg(test::make_config<Dim>(20, 0.02)), dr(cfg.dr()) {}

  // A disordered slab on a free-slip box, surface z = H + a cos(2 pi x / L) (a = 0: flat), with a
  // shear and strain flow so that the limiter of (9) lets du through.
  Particles<Dim> slab(double amplitude) {
    const int nx = Dim == 2 ? 32 : 16, ny = 8, nz = 14;
    std::array<int, Dim> n;
    n[0] = nx;
    if constexpr (Dim == 3) n[1] = ny;
    n[z] = nz + 3;
    box = Vec<Dim>::Constant(ny * dr);
    box[0] = nx * dr;
    box[z] = 2 * nz * dr;
    const double H = nz * dr;
    std::vector<Vec<Dim>> pts;
    for (const Vec<Dim>& x : test::lattice<Dim>(n, dr))
      if (x[z] < H + amplitude * std::cos(2 * std::numbers::pi * x[0] / box[0])) pts.push_back(x);
    test::perturb<Dim>(pts, 0.15 * dr, 20261223u);
    auto P = test::make_particles<Dim>(pts, cfg.fluid.rho0, dr);
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      P.u[i].setZero();
      P.u[i][0] = 0.4 * std::sin(P.r[i][z] / (3 * dr));
      P.u[i][z] = -0.2 * std::cos(P.r[i][0] / (4 * dr));
    }
    return P;
  }

  // Free-surface region as the paper defines it: flagged, or a flagged neighbour (owned or
  // ghost) within the kernel support.
  static bool in_region(const DeltaLesSph<Dim>& scheme, const Particles<Dim>& P, std::size_t i, double l) {
    if (P.free_surface[i]) return true;
    const auto& nl = scheme.neighbours();
    for (const unsigned j : nl.neighbours(i))
      if (P.free_surface[j] && (P.r[j] - P.r[i]).norm() < l) return true;
    return false;
  }

  Config cfg;
  double dr;
  Vec<Dim> box;
};
TYPED_TEST_SUITE(FreeSurfaceTest, test::Dims);

TYPED_TEST(FreeSurfaceTest, RegionKeepsOnlyTheTangentialShifting) {
  constexpr int Dim = TestFixture::Dim;
  const double U = this->cfg.scheme.U_max, l = this->cfg.l();
  for (double amplitude : {0.0, 2.5 * this->dr}) {
    for (bool keep_inward : {false, true}) {
      Config cfg = this->cfg;
      cfg.scheme.fs_keep_inward = keep_inward;
      auto P = this->slab(amplitude);
      MirrorWalls<Dim> walls(this->box, WallType::FreeSlip, cfg.fluid.rho0, cfg.scheme.c0);
      DeltaLesSph<Dim> scheme(cfg);
      test::evaluate<Dim>(scheme, P, walls);
      std::size_t region = 0, tangential = 0, broken = 0, frozen = 0;
      for (std::size_t i = 0; i < P.n_owned; ++i) {
        if (!this->in_region(scheme, P, i, l)) continue;
        ++region;
        const double normal_part = std::abs(P.normal[i].dot(P.du[i]));
        const bool no_normal = P.normal[i].squaredNorm() == 0;
        if (normal_part > 1e-12 * U || (no_normal && P.du[i].norm() > 0)) ++broken;
        if (P.lambda[i] < cfg.scheme.fs_lambda_freeze) {
          EXPECT_EQ(P.du[i].norm(), 0.0) << "lambda " << P.lambda[i] << " below the freeze threshold, particle " << i;
          ++frozen;
        }
        tangential += P.du[i].norm() > 1e-3 * U ? 1 : 0;
      }
      std::printf(
          "%dD, amplitude %.1f dr, keep_inward %d: %zu region particles, %zu shifting tangentially, %zu frozen, %zu with n.du != 0 or du without n\n",
          Dim, amplitude / this->dr, int(keep_inward), region, tangential, frozen, broken);
      SCOPED_TRACE(::testing::Message() << "surface amplitude " << amplitude / this->dr << " dr, keep_inward "
                                        << keep_inward);
      ASSERT_GT(region, 40u);
      EXPECT_GT(frozen, 0u);      // the outermost layer
      EXPECT_GT(tangential, 10u); // the treatment is not "du = 0 everywhere"
      if (!keep_inward) {
        EXPECT_EQ(broken, 0u) << "region particles with a normal component of du, or du without a normal";
      } else {
        EXPECT_GT(broken, 0u) << "the control (inward du kept) should break the invariant";
      }
    }
  }
}

// Two particles in free flight: the kernel holds one neighbour, so lambda = 0 and grad lambda = 0
// (no normal). With the freeze threshold at 0 only the missing normal can stop the shifting.
TYPED_TEST(FreeSurfaceTest, NoNormalMeansNoShifting) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> a = Vec<Dim>::Constant(0.05), b = a;
  b[0] += 0.9 * this->dr;
  b[z_axis<Dim>] += 0.3 * this->dr;
  for (bool keep_inward : {false, true}) {
    Config cfg = this->cfg;
    cfg.scheme.fs_lambda_freeze = 0.0;
    cfg.scheme.fs_keep_inward = keep_inward;
    auto P = test::make_particles<Dim>({a, b}, cfg.fluid.rho0, this->dr);
    P.u[0][0] = 0.5; // a relative velocity, so the limiter of (9) does not zero du itself
    DeltaLesSph<Dim> scheme(cfg);
    NoWalls<Dim> none;
    test::evaluate<Dim>(scheme, P, none);
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_TRUE(P.free_surface[i]);
      ASSERT_EQ(P.normal[i].squaredNorm(), 0.0);
      if (keep_inward) {
        EXPECT_GT(P.du[i].norm(), 0.0) << "control: the earlier rule keeps du without a normal";
      } else {
        EXPECT_EQ(P.du[i].norm(), 0.0) << "particle " << i;
      }
    }
  }
}

// With no particle flagged (both thresholds at 0) there is no region: du is untouched, unless
// fs_freeze_outside, which stops it wherever lambda < fs_lambda_freeze.
TYPED_TEST(FreeSurfaceTest, FreezeOutsideTheRegion) {
  constexpr int Dim = TestFixture::Dim;
  std::size_t fringe_moving = 0;
  for (bool freeze : {false, true}) {
    Config cfg = this->cfg;
    cfg.scheme.fs_lambda_surface = 0.0;
    cfg.scheme.fs_lambda_interior = 0.0;
    cfg.scheme.fs_freeze_outside = freeze;
    auto P = this->slab(0.0);
    MirrorWalls<Dim> walls(this->box, WallType::FreeSlip, cfg.fluid.rho0, cfg.scheme.c0);
    DeltaLesSph<Dim> scheme(cfg);
    test::evaluate<Dim>(scheme, P, walls);
    std::size_t moving = 0;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      ASSERT_FALSE(P.free_surface[i]);
      if (P.lambda[i] < cfg.scheme.fs_lambda_freeze) {
        if (freeze) {
          EXPECT_EQ(P.du[i].norm(), 0.0) << i;
        }
        moving += P.du[i].norm() > 0 ? 1 : 0;
      }
    }
    if (!freeze) fringe_moving = moving;
  }
  EXPECT_GT(fringe_moving, 0u) << "control: without fs_freeze_outside the fringe particles shift";
}

} // namespace
} // namespace sloshsph

// Discrete conservation of the rates pass (src/scheme/delta_les_sph.cpp, eq. 5, 6, 8, 13) on a
// random perturbed patch without walls: total momentum (and angular momentum without shifting),
// the inviscid power at round-off, the sign of the viscous powers, the tank loads; and the
// robustness of the passes for fragmented fluid (isolated particles, drops, jets).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "boundary/walls.hpp"
#include "scheme/delta_les_sph.hpp"
#include "scheme/terms/rates_terms.hpp"
#include "support/rates_reference.hpp"
#include "support/sph_fixtures.hpp"

namespace sloshsph {
namespace {

template <class T> class ConservationTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;

  ConservationTest() : cfg(test::make_config<Dim>()), dr(cfg.dr()), rho0(cfg.fluid.rho0) {
    cfg.fluid.nu = 1e-4; // a visible resolved viscous power next to the sub-grid one
  }

  // A perturbed patch with random velocities (|u| ~ U_max / 4) and densities rho0 (1 + 0.01 xi),
  // xi uniform in [-1, 1]; masses rho0 dr^Dim.
  Particles<Dim> random_patch(unsigned seed) const {
    const int n = Dim == 2 ? 20 : 11;
    auto pts = test::cube_lattice<Dim>(n, dr);
    test::perturb<Dim>(pts, 0.15 * dr, seed);
    auto P = test::make_particles<Dim>(pts, rho0, dr);
    std::mt19937 gen(seed + 1);
    std::uniform_real_distribution<double> xi(-1.0, 1.0);
    const double U = 0.25 * cfg.scheme.U_max;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      P.rho[i] = rho0 * (1.0 + 0.01 * xi(gen));
      for (int a = 0; a < Dim; ++a) P.u[i][a] = U * xi(gen);
    }
    return P;
  }

  Config cfg;
  double dr, rho0;
  NoWalls<Dim> no_walls;
};
TYPED_TEST_SUITE(ConservationTest, test::Dims);

// sum_i m_i (du_i/dt - g_eff) and its scale sum_i |m_i (du_i/dt - g_eff)|.
template <int Dim>
std::pair<Vec<Dim>, double> momentum_rate(const Particles<Dim>& P, const Rates<Dim>& k, const Vec<Dim>& g) {
  Vec<Dim> total = Vec<Dim>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const Vec<Dim> f = P.m[i] * (k.du[i] - g);
    total += f;
    scale += f.norm();
  }
  return {total, scale};
}

TYPED_TEST(ConservationTest, MomentumIsConservedWithoutShifting) {
  constexpr int Dim = TestFixture::Dim;
  this->cfg.scheme.shifting = false;
  auto P = this->random_patch(101);
  DeltaLesSph<Dim> scheme(this->cfg);
  const double a_tank = 3.7;
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, a_tank);
  const auto [total, scale] = momentum_rate<Dim>(P, e.rates, scheme.g_eff(a_tank * e_z<Dim>()));
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(total.norm(), 1e-13 * scale) << "scale " << scale;
}

TYPED_TEST(ConservationTest, AngularMomentumIsConservedWithoutShifting) {
  constexpr int Dim = TestFixture::Dim;
  // Pressure and viscous pair forces are central (along r_ji): no torque in total.
  this->cfg.scheme.shifting = false;
  auto P = this->random_patch(202);
  DeltaLesSph<Dim> scheme(this->cfg);
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, 0.0);
  const Vec<Dim> g = scheme.g_eff(Vec<Dim>::Zero());
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    Eigen::Vector3d r = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
    // 2D is the x-z plane: map (x, z) to (x, 0, z).
    const Vec<Dim> fi = P.m[i] * (e.rates.du[i] - g);
    for (int a = 0; a < Dim; ++a) {
      const int b = Dim == 2 ? 2 * a : a;
      r[b] = P.r[i][a];
      f[b] = fi[a];
    }
    torque += r.cross(f);
    scale += r.norm() * f.norm();
  }
  EXPECT_LT(torque.norm(), 1e-13 * scale) << "scale " << scale;
}

TYPED_TEST(ConservationTest, MomentumIsConservedWithShifting) {
  constexpr int Dim = TestFixture::Dim;
  ASSERT_TRUE(this->cfg.scheme.shifting);
  auto P = this->random_patch(303);
  DeltaLesSph<Dim> scheme(this->cfg);
  const double a_tank = -20.0;
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, a_tank);
  std::size_t shifted = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) shifted += P.du[i].norm() > 0 ? 1 : 0;
  // The 3D patch (11 layers, l = 2.7 dr) is mostly free-surface region, where du keeps only its
  // tangential part (none without a normal): 212 of its 1331 particles shift.
  ASSERT_GT(shifted, P.n_owned / 10) << "the ALE terms must be active";
  const auto [total, scale] = momentum_rate<Dim>(P, e.rates, scheme.g_eff(a_tank * e_z<Dim>()));
  EXPECT_LT(total.norm(), 1e-13 * scale) << "scale " << scale;
  EXPECT_TRUE(std::isfinite(e.report.powers[P_shifting]));
  EXPECT_NE(e.report.powers[P_shifting], 0.0);
}

TYPED_TEST(ConservationTest, InviscidPowerIsRoundOff) {
  constexpr int Dim = TestFixture::Dim;
  for (bool shifting : {false, true}) {
    SCOPED_TRACE(shifting ? "shifting on" : "shifting off");
    this->cfg.scheme.shifting = shifting;
    auto P = this->random_patch(404);
    DeltaLesSph<Dim> scheme(this->cfg);
    const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, 1.0);
    // The scale: sum_i V_i sum_j (|u_i . f^p_ij| + |p_i / rho_i drho^conv_ij|).
    const auto& nl = scheme.neighbours();
    const terms::Constants<double> kt = test::constants_of(this->cfg);
    double scale = 0;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      const terms::Row<Dim, double> row = test::row_of<Dim>(this->cfg, scheme, P, i);
      for (const std::size_t j : nl.neighbours(i)) {
        const terms::Pair<Dim, double> q = test::pair_of<Dim>(this->cfg, scheme, P, i, j);
        const auto fp = terms::PressureForce<Dim, double>::pair(kt, row, q);
        const auto conv = terms::LagrangianContinuity<Dim, double>::pair(kt, row, q);
        scale +=
            P.V[i] * (std::abs(P.u[i].dot(Eigen::Map<const Vec<Dim>>(fp.f))) + std::abs(P.p[i] / P.rho[i] * conv.drho));
      }
    }
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(std::abs(e.report.powers[P_inviscid_fluid]), 1e-13 * scale) << "scale " << scale << " W";
    // No walls: no wall power of any kind.
    EXPECT_EQ(e.report.powers[P_wall_pressure], 0.0);
    EXPECT_EQ(e.report.powers[P_viscous_wall], 0.0);
  }
}

// scheme.ale_divergence. The paper's sum form of div(rho du) in the ALE continuity (5),
// (rho_j du_j + rho_i du_i) . gradW V_j, is antisymmetric pair by pair, so sum_i V_i div_i = 0
// (round-off). The difference form is exact for uniform rho and du, where the sum form leaves
// 2 rho du . sum_j gradW V_j wherever the kernel is not full (the shifting's energy source,
// docs/notes/shifting_source.md).
TYPED_TEST(ConservationTest, AleDivergenceForms) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->random_patch(606);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls, 0.0); // builds the neighbour list and du
  const auto& nl = scheme.neighbours();
  using Ale = terms::AleShifting<Dim, double>;
  const terms::Constants<double> sum_form = test::constants_of(this->cfg),
                                 difference = test::constants_of(this->cfg, true);
  double total = 0, scale = 0, uniform_difference = 0, uniform_sum = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const terms::Row<Dim, double> row = test::row_of<Dim>(this->cfg, scheme, P, i);
    // Uniform rho = 1000 and du = 0.3 (each component).
    terms::Row<Dim, double> uniform = row;
    uniform.rho = 1000.0;
    for (int a = 0; a < Dim; ++a) uniform.du[a] = 0.3;
    for (const std::size_t j : nl.neighbours(i)) {
      const terms::Pair<Dim, double> q = test::pair_of<Dim>(this->cfg, scheme, P, i, j);
      const Eigen::Map<const Vec<Dim>> gW(q.gW);
      // div(rho du) alone: the ALE part minus its -rho_i du_ji . gradW V_j.
      const double div = Ale::pair(sum_form, row, q).drho + P.rho[i] * (P.du[j] - P.du[i]).dot(gW) * P.V[j];
      total += P.V[i] * div;
      scale += P.V[i] * std::abs(div);
      terms::Pair<Dim, double> u = q;
      u.drho = 0.0;
      for (int a = 0; a < Dim; ++a) u.du[a] = 0.3;
      uniform_difference += Ale::pair(difference, uniform, u).drho;
      uniform_sum += Ale::pair(sum_form, uniform, u).drho;
    }
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(std::abs(total), 1e-13 * scale) << "scale " << scale;
  EXPECT_EQ(uniform_difference, 0.0);
  EXPECT_GT(std::abs(uniform_sum), 1.0) << "the patch's edges leave sum_j gradW V_j != 0";
}

TYPED_TEST(ConservationTest, ViscousPowersAreDissipative) {
  constexpr int Dim = TestFixture::Dim;
  this->cfg.scheme.shifting = false;
  auto P = this->random_patch(505);
  DeltaLesSph<Dim> scheme(this->cfg);
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, 0.0);
  EXPECT_LT(e.report.powers[P_viscous], 0.0);
  EXPECT_LT(e.report.powers[P_turbulent], 0.0);
  EXPECT_TRUE(std::isfinite(e.report.powers[P_diffusion]));
  // The resolved part equals the symmetrised form of (13):
  // P_V = -1/2 sum_i sum_j K mu V_i V_j F(r) (u_ji . r_ji)^2 / r^2.
  const auto& nl = scheme.neighbours();
  const double K = 2.0 * (Dim + 2), mu = this->cfg.mu();
  double P_V = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i)
    for (const std::size_t j : nl.neighbours(i)) {
      const Vec<Dim> r_ji = P.r[j] - P.r[i];
      const double r2 = r_ji.squaredNorm(), ur = (P.u[j] - P.u[i]).dot(r_ji);
      P_V -= 0.5 * K * mu * P.V[i] * P.V[j] * scheme.kernel().F(std::sqrt(r2)) * ur * ur / r2;
    }
  EXPECT_NEAR(e.report.powers[P_viscous], P_V, 1e-10 * std::abs(P_V));
  // LES off: no sub-grid power.
  Config no_les = this->cfg;
  no_les.scheme.les = false;
  DeltaLesSph<Dim> laminar(no_les);
  auto Q = this->random_patch(505);
  const auto el = test::evaluate<Dim>(laminar, Q, this->no_walls, 0.0);
  EXPECT_EQ(el.report.powers[P_turbulent], 0.0);
  EXPECT_NEAR(el.report.powers[P_viscous], P_V, 1e-10 * std::abs(P_V));
}

TYPED_TEST(ConservationTest, TankLoadsWithoutWalls) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  for (double a_tank : {0.0, 5.0, -91.2}) {
    auto P = this->random_patch(606);
    DeltaLesSph<Dim> scheme(this->cfg);
    const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, a_tank);
    const double g = this->cfg.scheme.gravity + a_tank;
    double M = 0, sum_m_dw = 0, sum_m_w = 0;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      M += P.m[i];
      sum_m_dw += P.m[i] * e.rates.du[i][z];
      sum_m_w += P.m[i] * P.u[i][z];
    }
    EXPECT_EQ(e.report.Fz_pairs, 0.0);
    EXPECT_NEAR(e.report.Fz_momentum, -M * g - sum_m_dw, 1e-12 * M * std::max(std::abs(g), 1.0));
    // Nothing holds the fluid: the momentum balance sees no load either.
    const auto [total, scale] = momentum_rate<Dim>(P, e.rates, scheme.g_eff(a_tank * e_z<Dim>()));
    EXPECT_NEAR(e.report.Fz_momentum, 0.0, 1e-12 * (scale + M * std::abs(g)));
    EXPECT_NEAR(e.report.powers[P_non_inertial], -a_tank * sum_m_w, 1e-12 * std::abs(a_tank * M) + 1e-300);
  }
}

TYPED_TEST(ConservationTest, TankLoadsAgreeWithMirrorWalls) {
  constexpr int Dim = TestFixture::Dim;
  // With walls the fluid-fluid pairs still cancel, so F_z from the fluid-ghost pairs and from
  // the momentum balance are the same number up to round-off, in any state.
  auto P = this->random_patch(707);
  Vec<Dim> box = Vec<Dim>::Constant((Dim == 2 ? 20 : 11) * this->dr);
  box[z_axis<Dim>] *= 1.5;
  for (WallType type : {WallType::FreeSlip, WallType::NoSlip}) {
    MirrorWalls<Dim> walls(box, type, this->rho0, this->cfg.scheme.c0);
    DeltaLesSph<Dim> scheme(this->cfg);
    auto Q = P;
    const double a_tank = 7.0;
    const auto e = test::evaluate<Dim>(scheme, Q, walls, a_tank);
    ASSERT_GT(Q.n_ghost(), 0u);
    double M = 0;
    for (std::size_t i = 0; i < Q.n_owned; ++i) M += Q.m[i];
    const auto [total, scale] = momentum_rate<Dim>(Q, e.rates, scheme.g_eff(a_tank * e_z<Dim>()));
    EXPECT_NEAR(e.report.Fz_pairs, e.report.Fz_momentum, 1e-12 * (scale + M * 9.81));
    // The total force of the ghosts on the fluid is minus the load on the tank.
    EXPECT_NEAR(total[z_axis<Dim>], -e.report.Fz_pairs, 1e-12 * scale);
  }
}

// The powers account for the whole rate of change of E_K + E_P + E_C (docs/scheme.md, section 6),
// computed here from the rates themselves:
//   dE_K/dt = sum m u . du/dt,  dE_P/dt = sum m g dz/dt (dz/dt = w + dw_shift),
//   dE_C/dt = sum m p / rho^2 drho/dt,
// must equal the sum of the powers in the closure, at any state, with walls or not, and with the
// state equation cut at p = 0 (scheme.min_pressure; about half the patch is then at the cut).
TYPED_TEST(ConservationTest, InstantaneousEnergyBudgetCloses) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  const double g = this->cfg.scheme.gravity;
  Vec<Dim> box = Vec<Dim>::Constant((Dim == 2 ? 20 : 11) * this->dr);
  box[z] *= 1.5;
  for (double p_min : {-std::numeric_limits<double>::infinity(), 0.0}) {
    MirrorWalls<Dim> free_slip(box, WallType::FreeSlip, this->rho0, this->cfg.scheme.c0, false, 0, true, p_min);
    MirrorWalls<Dim> no_slip(box, WallType::NoSlip, this->rho0, this->cfg.scheme.c0, false, 0, true, p_min);
    const std::array<const WallModel<Dim>*, 3> models = {&this->no_walls, &free_slip, &no_slip};
    for (const WallModel<Dim>* W : models) {
      for (bool shifting : {false, true}) {
        SCOPED_TRACE(::testing::Message()
                     << (W == &this->no_walls ? "no walls" : (W->no_slip() ? "no-slip" : "free-slip"))
                     << (shifting ? ", shifting" : "") << ", min_pressure " << p_min);
        Config cfg = this->cfg;
        cfg.scheme.shifting = shifting;
        cfg.scheme.min_pressure = p_min;
        DeltaLesSph<Dim> scheme(cfg);
        auto P = this->random_patch(808);
        const double a_tank = -35.0;
        const auto e = test::evaluate<Dim>(scheme, P, *W, a_tank);
        double dE = 0, scale = 0;
        for (std::size_t i = 0; i < P.n_owned; ++i) {
          const double dEK = P.m[i] * P.u[i].dot(e.rates.du[i]);
          const double dEP = P.m[i] * g * e.rates.dr[i][z];
          const double dEC = P.m[i] * P.p[i] / (P.rho[i] * P.rho[i]) * e.rates.drho[i];
          dE += dEK + dEP + dEC;
          scale += std::abs(dEK) + std::abs(dEP) + std::abs(dEC);
        }
        double closure = 0;
        for (std::size_t k = 0; k < n_powers; ++k)
          if (in_closure(k)) closure += e.report.powers[k];
        EXPECT_NEAR(dE, closure, 1e-12 * scale) << "scale " << scale << " W";
        if (!shifting) {
          EXPECT_EQ(e.report.powers[P_shifting], 0.0);
        }
        if (p_min == 0.0) {
          EXPECT_EQ(*std::min_element(P.p.begin(), P.p.begin() + P.n_owned), 0.0);
        }
      }
    }
  }
}

// Walls at rest do no work (docs/notes/blowup_investigation.md): without gravity (no hydrostatic
// correction of the ghosts) the pressure/compression power of the fluid-ghost pairs cancels pair by
// pair (i with j's image against j with i's image) when the inviscid terms see the ghosts' mirrored
// velocity, for free-slip and no-slip walls alike. With the no-slip (reversed) velocity in the
// continuity equation it does not: that was the energy source of the violent phase.
TYPED_TEST(ConservationTest, WallPressureDoesNoWorkWithoutGravity) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> box = Vec<Dim>::Constant((Dim == 2 ? 20 : 11) * this->dr);
  box[z_axis<Dim>] *= 1.5;
  const double a_tank = -this->cfg.scheme.gravity; // g_eff = 0
  for (double p_min : {-std::numeric_limits<double>::infinity(), 0.0}) {
    for (WallType type : {WallType::FreeSlip, WallType::NoSlip}) {
      for (bool shifting : {false, true}) {
        SCOPED_TRACE(::testing::Message() << (type == WallType::NoSlip ? "no-slip" : "free-slip")
                                          << (shifting ? ", shifting" : "") << ", min_pressure " << p_min);
        auto power = [&](bool no_slip_continuity) {
          // The wall model chooses the velocity the inviscid terms see (scheme.no_slip_continuity).
          MirrorWalls<Dim> walls(box, type, this->rho0, this->cfg.scheme.c0, false, 0, true, p_min, no_slip_continuity);
          Config cfg = this->cfg;
          cfg.scheme.shifting = shifting;
          cfg.scheme.min_pressure = p_min;
          cfg.scheme.no_slip_continuity = no_slip_continuity;
          DeltaLesSph<Dim> scheme(cfg);
          auto P = this->random_patch(1212);
          const auto e = test::evaluate<Dim>(scheme, P, walls, a_tank);
          EXPECT_GT(P.n_ghost(), 0u);
          double scale = 0; // sum_i V_i |p_i| |u_i| / dr: the size of one particle's pressure work
          for (std::size_t i = 0; i < P.n_owned; ++i) scale += P.V[i] * std::abs(P.p[i]) * P.u[i].norm() / this->dr;
          return std::make_pair(e.report.powers[P_wall_pressure], scale);
        };
        const auto [mirrored, scale] = power(false);
        EXPECT_LT(std::abs(mirrored), 1e-12 * scale) << "scale " << scale << " W";
        if (type == WallType::NoSlip) {
          const auto [reversed, scale_r] = power(true);
          EXPECT_GT(std::abs(reversed), 1e-5 * scale_r) << "the reversed velocity should do work here";
        }
      }
    }
  }
}

// "Every loop writes only to its own particle, every sum is serial": the rates, the derived
// fields and the report are bitwise the same with one thread and with several.
TYPED_TEST(ConservationTest, ResultsDoNotDependOnThreadCount) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> box = Vec<Dim>::Constant((Dim == 2 ? 20 : 11) * this->dr);
  box[z_axis<Dim>] *= 1.5;
  MirrorWalls<Dim> walls(box, WallType::NoSlip, this->rho0, this->cfg.scheme.c0);
  const int threads = omp_get_max_threads();
  auto run = [&](int nt) {
    omp_set_num_threads(nt);
    DeltaLesSph<Dim> scheme(this->cfg);
    auto P = this->random_patch(909);
    auto e = test::evaluate<Dim>(scheme, P, walls, -12.0);
    omp_set_num_threads(threads);
    return std::make_pair(P, e);
  };
  const auto [P1, e1] = run(1);
  const auto [P4, e4] = run(std::max(threads, 4));
  ASSERT_EQ(P1.size(), P4.size());
  for (std::size_t i = 0; i < P1.n_owned; ++i) {
    EXPECT_EQ(e1.rates.drho[i], e4.rates.drho[i]) << i;
    EXPECT_EQ(e1.rates.du[i], e4.rates.du[i]) << i;
    EXPECT_EQ(e1.rates.dr[i], e4.rates.dr[i]) << i;
    EXPECT_EQ(P1.lambda[i], P4.lambda[i]) << i;
    EXPECT_EQ(P1.du[i], P4.du[i]) << i;
    EXPECT_EQ(P1.free_surface[i], P4.free_surface[i]) << i;
  }
  for (std::size_t k = 0; k < n_powers; ++k) EXPECT_EQ(e1.report.powers[k], e4.report.powers[k]) << power_names[k];
  EXPECT_EQ(e1.report.Fz_pairs, e4.report.Fz_pairs);
  EXPECT_EQ(e1.report.Fz_momentum, e4.report.Fz_momentum);
  EXPECT_EQ(e1.report.n_free_surface, e4.report.n_free_surface);
}

// Every derived field and rate of the owned particles is finite, and lambda in [0, 1].
template <int Dim> void expect_finite(const DeltaLesSph<Dim>& scheme, const Particles<Dim>& P, const Rates<Dim>& k,
                                      const StageReport& rep) {
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_TRUE(std::isfinite(k.drho[i])) << i;
    EXPECT_TRUE(k.du[i].allFinite()) << i;
    EXPECT_TRUE(k.dr[i].allFinite()) << i;
    EXPECT_TRUE(P.grad_rho[i].allFinite()) << i;
    EXPECT_TRUE(scheme.velocity_gradient(P, i).allFinite()) << i;
    EXPECT_TRUE(std::isfinite(P.normD[i])) << i;
    EXPECT_TRUE(P.normal[i].allFinite()) << i;
    EXPECT_TRUE(P.du[i].allFinite()) << i;
    EXPECT_GE(P.lambda[i], 0.0) << i;
    EXPECT_LE(P.lambda[i], 1.0) << i;
  }
  for (double w : rep.powers) EXPECT_TRUE(std::isfinite(w));
  EXPECT_TRUE(std::isfinite(rep.Fz_pairs));
  EXPECT_TRUE(std::isfinite(rep.Fz_momentum));
  EXPECT_TRUE(std::isfinite(rep.max_acc));
}

TYPED_TEST(ConservationTest, FragmentedFluidGivesFiniteRates) {
  constexpr int Dim = TestFixture::Dim;
  const double dr = this->dr, l = this->cfg.l();
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> xi(-1.0, 1.0);
  auto at = [&](std::initializer_list<double> c) {
    Vec<Dim> x = Vec<Dim>::Constant(0.05);
    int a = 0;
    for (double v : c) x[a++] += v;
    return x;
  };
  struct Case {
    const char* name;
    std::vector<Vec<Dim>> pts;
  };
  std::vector<Case> cases;
  cases.push_back({"isolated", {at({0.0}), at({3 * l}), at({0.0, 3 * l})}});
  cases.push_back({"pair", {at({0.0}), at({0.8 * dr})}});
  cases.push_back({"coincident", {at({0.0}), at({0.0}), at({0.9 * dr})}});
  std::vector<Vec<Dim>> jet;
  for (int k = 0; k < 7; ++k) jet.push_back(at({k * dr})); // collinear: L singular, n > Dim
  cases.push_back({"jet", jet});
  std::vector<Vec<Dim>> sheet; // coplanar in 3D (singular L), a small blob in 2D
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) sheet.push_back(at({a * dr, b * dr}));
  cases.push_back({"sheet", sheet});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    for (bool walls_on : {false, true}) {
      auto P = test::make_particles<Dim>(c.pts, this->rho0, dr);
      for (std::size_t i = 0; i < P.n_owned; ++i) {
        P.rho[i] *= 1.0 + 0.01 * xi(gen);
        for (int a = 0; a < Dim; ++a) P.u[i][a] = xi(gen);
      }
      DeltaLesSph<Dim> scheme(this->cfg);
      Rates<Dim> rates;
      StageReport rep;
      // The same drops next to a corner of a box (ghosts join them).
      MirrorWalls<Dim> walls(Vec<Dim>::Constant(0.05 + 0.5 * dr), WallType::NoSlip, this->rho0, this->cfg.scheme.c0);
      if (walls_on) {
        for (auto& x : P.r) x -= Vec<Dim>::Constant(0.05 - 0.6 * dr);
        // Keep every particle inside the box.
        for (auto& x : P.r) x = x.cwiseMax(0.3 * dr).cwiseMin(0.05 + 0.2 * dr);
      }
      const WallModel<Dim>& W = walls_on ? static_cast<const WallModel<Dim>&>(walls) : this->no_walls;
      EXPECT_NO_THROW(
          scheme.evaluate(P, W, BodyForce<Dim>(scheme.g_eff(2.0 * e_z<Dim>()), 2.0 * e_z<Dim>()), rates, rep));
      expect_finite<Dim>(scheme, P, rates, rep);
    }
  }
  // An isolated particle only falls with g_eff and keeps its density.
  auto P = test::make_particles<Dim>({at({0.0})}, this->rho0, dr);
  P.u[0] = Vec<Dim>::Constant(0.3);
  DeltaLesSph<Dim> scheme(this->cfg);
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls, 2.0);
  EXPECT_EQ(e.rates.drho[0], 0.0);
  EXPECT_LT((e.rates.du[0] - scheme.g_eff(2.0 * e_z<Dim>())).norm(), 1e-15);
  EXPECT_EQ(P.lambda[0], 0.0);
  EXPECT_TRUE(P.free_surface[0]);
  EXPECT_EQ(P.du[0].norm(), 0.0);
}

} // namespace
} // namespace sloshsph

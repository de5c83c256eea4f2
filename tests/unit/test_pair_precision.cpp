// What single-precision pair arithmetic (scheme.pair_precision = "single", the default) changes
// against double, on the same state (docs/performance.md, "Error budget"): a disordered patch with
// random velocities and densities next to free-slip and no-slip walls, every term on.
#include "support/sph_fixtures.hpp"

#include <cmath>
#include <cstdio>
#include <random>

using namespace sloshsph;

namespace {

template <int Dim> struct Pair {
  test::Evaluation<Dim> single, dbl;
  Particles<Dim> P;
};

// One state evaluated with both precisions: a perturbed lattice in the box's lower corner, so that
// it has walls below and on the sides and a free surface above.
template <int Dim> Pair<Dim> evaluate_both(WallType walls, unsigned seed) {
  Config cfg = test::make_config<Dim>();
  const double dr = cfg.dr(), rho0 = cfg.fluid.rho0;
  const int n = Dim == 2 ? 20 : 10;
  auto pts = test::cube_lattice<Dim>(n, dr);
  test::perturb<Dim>(pts, 0.15 * dr, seed);
  for (auto& x : pts)
    for (int a = 0; a < Dim; ++a) x[a] = std::max(x[a], 0.2 * dr); // inside the box
  Pair<Dim> out;
  out.P = test::make_particles<Dim>(pts, rho0, dr);
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> xi(-1.0, 1.0);
  for (std::size_t i = 0; i < out.P.n_owned; ++i) {
    out.P.rho[i] = rho0 * (1.0 + 0.01 * xi(gen));
    for (int a = 0; a < Dim; ++a) out.P.u[i][a] = 0.25 * cfg.scheme.U_max * xi(gen);
  }
  const Vec<Dim> box = Vec<Dim>::Constant(4.0 * n * dr);
  const MirrorWalls<Dim> mirror(box, walls, rho0, cfg.scheme.c0);
  for (PairPrecision precision : {PairPrecision::Double, PairPrecision::Single}) {
    cfg.scheme.pair_precision = precision;
    DeltaLesSph<Dim> scheme(cfg);
    Particles<Dim> P = out.P;
    (precision == PairPrecision::Double ? out.dbl : out.single) = test::evaluate<Dim>(scheme, P, mirror, 2.0);
  }
  return out;
}

// sum |a - b| / sum |b| over the owned particles, for a scalar or vector rate.
template <class A> double relative_l1(const std::vector<A>& a, const std::vector<A>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if constexpr (std::is_same_v<A, double>) {
      num += std::abs(a[i] - b[i]);
      den += std::abs(b[i]);
    } else {
      num += (a[i] - b[i]).norm();
      den += b[i].norm();
    }
  }
  return den > 0 ? num / den : 0.0;
}

template <int Dim> void expect_within_budget(WallType walls) {
  const Pair<Dim> e = evaluate_both<Dim>(walls, 7);
  const double e_drho = relative_l1(e.single.rates.drho, e.dbl.rates.drho);
  const double e_du = relative_l1(e.single.rates.du, e.dbl.rates.du);
  const auto& ps = e.single.report.powers;
  const auto& pd = e.dbl.report.powers;
  // The powers against the largest of them (the pressure work on the walls, the shifting power...).
  double scale = 0;
  for (double p : pd) scale = std::max(scale, std::abs(p));
  double e_power = 0;
  for (std::size_t k = 0; k < n_powers; ++k) e_power = std::max(e_power, std::abs(ps[k] - pd[k]) / scale);
  const double e_load = std::abs(e.single.report.Fz_pairs - e.dbl.report.Fz_pairs) / std::abs(e.dbl.report.Fz_pairs);
  std::printf("%dD: drho/dt %.2e, du/dt %.2e, powers %.2e of the largest, F_z %.2e (relative)\n", Dim, e_drho, e_du,
              e_power, e_load);
  // Measured 2026-12-24: 2D drho/dt 2.1e-7, du/dt 1.9e-7, powers 7e-8, F_z 3.2e-7; 3D 2.4e-7,
  // 2.2e-7, 1.3e-7, 1.5e-7: a few float epsilons (6e-8), because positions are differenced in
  // double before they are rounded. The bound, 1e-6, is about 15 epsilons.
  EXPECT_LT(e_drho, 1e-6);
  EXPECT_LT(e_du, 1e-6);
  EXPECT_LT(e_power, 1e-6);
  EXPECT_LT(e_load, 1e-6);
  EXPECT_GT(e_drho + e_du, 0.0); // the two precisions were really both run
}

} // namespace

TEST(PairPrecision, SingleIsWithinItsErrorBudget2D) {
  expect_within_budget<2>(WallType::FreeSlip);
  expect_within_budget<2>(WallType::NoSlip);
}

TEST(PairPrecision, SingleIsWithinItsErrorBudget3D) {
  expect_within_budget<3>(WallType::FreeSlip);
  expect_within_budget<3>(WallType::NoSlip);
}

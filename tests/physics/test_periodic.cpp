// Periodic boundaries (walls.periodic) and the known-answer flows of [initial]: a lattice at
// rest in a fully periodic box has no boundary at all; a sinusoidal shear decays at the viscous
// rate, and the viscous dissipation of the budget equals the kinetic energy lost (issue 3).
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace sloshsph;

namespace {
// The Taylor-Green case of the validation suite, made smaller or changed by the overrides.
Config periodic_case(std::vector<std::string> overrides) {
  overrides.push_back("output.directory=" + std::string(::testing::TempDir()) + "periodic");
  return test_support::test_case("cases/validation/taylor_green.toml", overrides);
}
} // namespace

// At rest on the lattice of a fully periodic box every particle sees the same neighbourhood:
// no free surface, no rate at all (to double round-off, with double pair arithmetic), whatever the
// position in the box.
TEST(Periodic, LatticeAtRestHasNoBoundary) {
  const Config cfg = periodic_case({"resolution.N=20", "initial.flow=rest", "scheme.pair_precision=\"double\""});
  Simulation<2> sim(cfg);
  const auto& P = sim.particles();
  ASSERT_EQ(P.n_owned, 400u);
  EXPECT_EQ(sim.report().n_free_surface, 0u);
  for (int s = 0; s < 5; ++s) sim.advance();
  double max_u = 0, max_drho = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    max_u = std::max(max_u, P.u[i].norm());
    max_drho = std::max(max_drho, std::abs(P.rho[i] - cfg.fluid.rho0));
  }
  EXPECT_LT(max_u, 1e-12); // m/s
  EXPECT_LT(max_drho, 1e-12 * cfg.fluid.rho0);
  for (std::size_t i = 0; i < P.n_owned; ++i) EXPECT_NEAR(P.lambda[i], P.lambda[0], 1e-12);
}

// u = U sin(k z) e_x, k = 2 pi / D: E_K decays as exp(-2 nu k^2 t). The rows of particles slide
// over each other without disorder, so the check isolates the viscous term (8) and its power (13):
// the integrated viscous dissipation E_D_V equals the kinetic energy lost within 2% (measured:
// 5e-5), and the decay follows the exact rate within 3% at N = 50 (measured: +2.5%, the
// discretisation error of the SPH Laplacian at k l = 0.5; docs/verification.md).
TEST(Periodic, ShearDecayViscousDissipationEqualsKineticEnergyLost) {
  const Config cfg = periodic_case({"resolution.N=50", "initial.flow=shear", "end_time=0.5"});
  Simulation<2> sim(cfg);
  double EK0 = -1, EK = 0, ED_V = 0, ED_rest = 0, t = 0;
  sim.run([&](const Observation<2>& o) {
    if (EK0 < 0) EK0 = o.budget.E_K;
    EK = o.budget.E_K;
    ED_V = o.budget.E_D_viscous;
    ED_rest = o.budget.E_D_diffusion + o.budget.E_D_shifting + o.budget.E_D_turbulent;
    t = o.t;
  });
  const double k = 2 * std::numbers::pi / cfg.tank.height;
  const double exact = std::exp(-2 * cfg.fluid.nu * k * k * t);
  const double lost = EK0 - EK;
  std::printf("E_K(t)/E_K(0) = %.5f, exact %.5f; E_D_V / lost = %.6f; other dissipation %.2e of lost\n", EK / EK0,
              exact, ED_V / lost, ED_rest / lost);
  EXPECT_NEAR(t, 0.5, 1e-12);
  EXPECT_NEAR(ED_V / lost, 1.0, 0.02);
  EXPECT_NEAR((EK / EK0) / exact, 1.0, 0.03);
  EXPECT_LT(std::abs(ED_rest) / lost, 1e-3);
}

// Results must not depend on the number of OpenMP threads, nor on the neighbour list's skin (when
// it is rebuilt): bitwise, for the same build.
#include "scheme/isa.hpp"
#include "support/checks.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

using namespace sloshsph;

using test_support::expect_bitwise_equal;
using test_support::run_with;

// The paper's 2D case through the release (violent enough to exercise shifting and the surface).
TEST(Threads, BitwiseIdentical2D) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", {"end_time=0.2"});
  expect_bitwise_equal(run_with<2>(cfg, 1, 300), run_with<2>(cfg, 2, 300));
}

TEST(Threads, BitwiseIdentical3D) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_3d.toml", {"motion.law=\"release\""});
  expect_bitwise_equal(run_with<3>(cfg, 1, 20), run_with<3>(cfg, 2, 20));
}

// A box with a baffle open below 1 cm (thinner than l: the plate hides the pairs across it but
// through the opening, neighbours/plate_view.hpp), swayed so that the liquid flows through it.
Config swayed_baffle() {
  return test_support::test_case("cases/test/baffle_2d.toml",
                                 {"motion_x.law=\"harmonic\"", "motion_x.amplitude=0.004", "motion_x.frequency=3.0",
                                  "motion_x.cycles=2", "end_time=0.1"});
}

TEST(Threads, BitwiseIdenticalThroughABaffle) {
  const Config cfg = swayed_baffle();
  expect_bitwise_equal(run_with<2>(cfg, 1, 400), run_with<2>(cfg, 2, 400));
}

TEST(NeighbourSkin, BitwiseIndependentThroughABaffle) {
  Config cfg = swayed_baffle();
  cfg.scheme.neighbour_skin = 0.0;
  const auto a = run_with<2>(cfg, 2, 400);
  cfg.scheme.neighbour_skin = 0.3;
  expect_bitwise_equal(a, run_with<2>(cfg, 2, 400));
}

// The skin only decides when the neighbour list is rebuilt; rows sorted by index visit the pairs
// within l in the same order whatever the build, so skin 0 (a rebuild at every RK stage) and a wide
// skin (rebuilds every few steps) give the same bits. A particle pushed behind a wall could meet a
// ghost that exists only with the wider reach; these runs have none.
TEST(NeighbourSkin, BitwiseIndependent2D) {
  Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", {"end_time=0.2"});
  cfg.scheme.neighbour_skin = 0.0;
  Simulation<2> fresh(cfg);
  fresh.run(nullptr, 300);
  cfg.scheme.neighbour_skin = 0.3;
  Simulation<2> reused(cfg);
  reused.run(nullptr, 300);
  // The wide skin must really have reused the list: fewer builds than stages.
  EXPECT_GE(fresh.scheme().neighbour_builds(), 4 * 300);
  EXPECT_LT(reused.scheme().neighbour_builds(), 0.5 * fresh.scheme().neighbour_builds());
  expect_bitwise_equal(fresh.particles(), reused.particles());
}

TEST(NeighbourSkin, BitwiseIndependent3D) {
  Config cfg = test_support::test_case("cases/test/hydrostatic_3d.toml", {"motion.law=\"release\""});
  cfg.scheme.neighbour_skin = 0.0;
  const auto a = run_with<3>(cfg, 2, 20);
  cfg.scheme.neighbour_skin = 0.2;
  expect_bitwise_equal(a, run_with<3>(cfg, 2, 20));
}

// The pair kernels give the same bits on every instruction set this binary and CPU can run
// (scheme/isa.hpp): the state and the stage's powers, loads and bounds, through the release.
template <int Dim> void expect_same_on_every_isa(const Config& cfg, long steps) {
  const Isa chosen = active_isa();
  std::vector<Particles<Dim>> states;
  std::vector<StageReport> reports;
  for (Isa isa : supported_isas()) {
    select_isa(isa);
    Simulation<Dim> sim(cfg);
    sim.run(nullptr, steps);
    states.push_back(sim.particles());
    reports.push_back(sim.report());
  }
  select_isa(chosen);
  for (std::size_t k = 1; k < states.size(); ++k) {
    SCOPED_TRACE(std::string(isa_name(supported_isas()[k])) + " against " + std::string(isa_name(supported_isas()[0])));
    expect_bitwise_equal(states[0], states[k]);
    const StageReport &a = reports[0], &b = reports[k];
    EXPECT_EQ(std::memcmp(a.powers.data(), b.powers.data(), sizeof(a.powers)), 0);
    for (auto [x, y] : {std::pair{a.Fz_pairs, b.Fz_pairs}, {a.max_acc, b.max_acc}, {a.max_stiffness, b.max_stiffness}})
      EXPECT_EQ(std::memcmp(&x, &y, sizeof(double)), 0);
  }
}

TEST(InstructionSets, BitwiseIdentical2D) {
  // This machine should run more than the baseline, else the test compares nothing.
  if (supported_isas().size() < 2) GTEST_SKIP() << "this CPU runs only " << isa_name(supported_isas()[0]);
  expect_same_on_every_isa<2>(test_support::test_case("cases/test/paper_2d_lowres.toml", {"end_time=0.2"}), 300);
}

TEST(InstructionSets, BitwiseIdentical3D) {
  if (supported_isas().size() < 2) GTEST_SKIP() << "this CPU runs only " << isa_name(supported_isas()[0]);
  expect_same_on_every_isa<3>(test_support::test_case("cases/test/hydrostatic_3d.toml", {"motion.law=\"release\""}),
                              20);
}

// An unknown SLOSHSPH_ISA is named, with the choices.
TEST(InstructionSets, NamesAreTheOnesTheEnvironmentTakes) {
  EXPECT_EQ(isa_name(Isa::x86_64_v2), "x86-64-v2");
  EXPECT_EQ(isa_name(Isa::x86_64_v4), "x86-64-v4");
  EXPECT_EQ(supported_isas()[0], Isa::x86_64_v2);
}

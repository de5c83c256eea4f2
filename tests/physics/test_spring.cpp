// The tank on springs coupled to the liquid (motion.law = "spring_mass", docs/motion_laws.md): the
// energy of tank + spring + liquid closes like the liquid's alone, and replaying the coupled run's
// tank motion as an imposed displacement table gives the same liquid dissipation.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

using namespace sloshsph;

namespace {
// The low-resolution oil case, released at t = 0.01 s, to the first bottom of the stroke (t ~ 1.1 T)
// with some structural damping and friction so that every term of (S1) is exercised.
const std::vector<std::string> kCase = {"resolution.N=12",      "motion.t_release=0.01",
                                        "end_time=0.18",        "motion.damping_ratio=0.01",
                                        "motion.friction=0.01", "output.snapshot_interval=0"};
} // namespace

TEST(Spring, SystemEnergyClosesAndAnImposedReplayDissipatesTheSame) {
  const Config cfg = test_support::test_case("cases/spring/oil_2d.toml", kCase);
  Simulation<2> coupled(cfg);
  ASSERT_NE(coupled.spring(), nullptr);
  std::vector<double> t, z;
  double worst_sys = 0, worst_liquid = 0, worst_gap = 0, z_max = 0;
  BudgetRow last;
  coupled.run([&](const Observation<2>& o) {
    t.push_back(o.t);
    z.push_back(o.tank.z);
    z_max = std::max(z_max, o.tank.z);
    worst_sys = std::max(worst_sys, std::abs(o.budget.closure_system_rel));
    worst_liquid = std::max(worst_liquid, std::abs(o.budget.closure_rel));
    worst_gap = std::max(worst_gap, std::abs(o.budget.closure_system_rel - o.budget.closure_rel));
    last = o.budget;
  });
  const double E_tank0 = coupled.budget().E_tank0();
  std::printf(
      "first stroke %.4f L; closure: system %.2e dE, liquid %.2e dE, their gap %.2e dE; "
      "E_D liquid %.5g J, structure %.5g J, tank + spring lost %.5g J\n",
      z_max / cfg.tank.length, worst_sys, worst_liquid, worst_gap, last.E_D_total, last.E_D_struct,
      E_tank0 - last.E_K_tank - last.E_spring);
  EXPECT_GT(z_max, 0.1); // the tank did swing through the first stroke
  EXPECT_GT(last.E_D_struct_coulomb, 0);
  EXPECT_GT(last.E_D_struct_viscous, 0);
  EXPECT_LT(worst_sys, 5e-3); // the tolerance of Budget.Paper2DFirstPeriod
  EXPECT_LT(worst_gap, 1e-4); // the tank adds (almost) nothing to the residual

  // The same motion imposed: a displacement table of every step of the coupled run.
  const auto table = std::filesystem::temp_directory_path() / "sloshsph_spring_replay.csv";
  {
    std::ofstream f(table);
    f.precision(17);
    f << "time,z\n";
    for (std::size_t k = 0; k < t.size(); ++k) f << t[k] << "," << z[k] << "\n";
  }
  Config imposed = cfg;
  imposed.motion.law = MotionLawKind::Table;
  imposed.motion.table_file = table.string();
  imposed.motion.table_column = TableColumn::Displacement;
  Simulation<2> replay(imposed);
  BudgetRow last_replay;
  replay.run([&](const Observation<2>& o) { last_replay = o.budget; });
  const double rel = (last_replay.E_D_total - last.E_D_total) / last.E_D_total;
  std::printf("E_D liquid: coupled %.6g J, imposed replay %.6g J, difference %+.2f%%\n", last.E_D_total,
              last_replay.E_D_total, 100 * rel);
  EXPECT_LT(std::abs(rel), 0.02);
}

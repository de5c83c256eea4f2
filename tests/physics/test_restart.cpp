// A restart from a checkpoint continues bitwise identically to the uninterrupted run (same build,
// same threads), through the violent phase in 2D and in 3D; SIGTERM checkpoints and exits with 75.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sloshsph;

namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The command-line tests' runs of the low-resolution 2D case in a fresh folder `base`: one of
// `steps` steps in base/whole, and the same stopped by the signal path at `cut_at`
// (--signal-at-step: a checkpoint, exit 75) in base/cut.
struct CliRuns {
  fs::path base;
  std::string bin = SLOSHSPH_BINARY, cs = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml";
  std::string common;
  CliRuns(const std::string& name, long steps)
      : base(fs::temp_directory_path() / name),
        common(" --threads 1 --max-steps " + std::to_string(steps) + " --set output.snapshot_interval=0 ") {
    fs::remove_all(base);
    fs::create_directories(base);
  }
  int run(const std::string& args) const { return std::system((bin + " " + args + " 2>/dev/null").c_str()); }
  void whole() const { ASSERT_EQ(run("run " + cs + common + "-o " + (base / "whole").string()), 0); }
  void cut(long cut_at) const {
    const int status =
        run("run " + cs + common + "--signal-at-step " + std::to_string(cut_at) + " -o " + (base / "cut").string());
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 75);
  }
  void restart_cut(long steps) const {
    ASSERT_EQ(run("restart " + (base / "cut").string() + " --threads 1 --max-steps " + std::to_string(steps)), 0);
  }
};

template <int Dim> void expect_same_state(const Simulation<Dim>& a, const Simulation<Dim>& b) {
  ASSERT_EQ(a.steps(), b.steps());
  const double ta = a.time(), tb = b.time();
  ASSERT_EQ(std::memcmp(&ta, &tb, sizeof(double)), 0);
  const auto &P = a.particles(), &Q = b.particles();
  ASSERT_EQ(P.n_owned, Q.n_owned);
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    ASSERT_EQ(std::memcmp(P.r[i].data(), Q.r[i].data(), sizeof(double) * Dim), 0) << "r " << i;
    ASSERT_EQ(std::memcmp(P.u[i].data(), Q.u[i].data(), sizeof(double) * Dim), 0) << "u " << i;
    ASSERT_EQ(std::memcmp(&P.rho[i], &Q.rho[i], sizeof(double)), 0) << "rho " << i;
  }
  for (std::size_t k = 0; k < n_powers; ++k)
    ASSERT_EQ(std::memcmp(&a.budget().integrals()[k], &b.budget().integrals()[k], sizeof(double)), 0) << power_names[k];
  const TankDof ya = a.tank_dof(), yb = b.tank_dof(); // spring_mass: the tank's own state
  ASSERT_EQ(std::memcmp(&ya.z, &yb.z, sizeof(double)), 0) << "tank z";
  ASSERT_EQ(std::memcmp(&ya.w, &yb.w, sizeof(double)), 0) << "tank w";
  const TankState sa = a.tank(), sb = b.tank();
  ASSERT_EQ(std::memcmp(&sa.a, &sb.a, sizeof(double)), 0) << "tank a";
}

// The ghost count the time series writes is compared step by step too (issue 56, item 8): the
// restart builds its neighbour list at the checkpoint's step, the uninterrupted run at the last
// reordering (every 25 steps) or when a particle moved half the skin, so their ghost ranges (made
// within l + skin) can differ; the count of the images within l depends on the state alone.
// without_order: the checkpoint lacks the particles' order keys, as one of an older version does.
template <int Dim> void check_restart(const Config& cfg, long at, long end, bool without_order = false) {
  std::vector<std::size_t> ghosts_whole, ghosts_second;
  auto record = [](const Simulation<Dim>& sim, long from, std::vector<std::size_t>& n) {
    return [&sim, from, &n](const Observation<Dim>& o) {
      if (o.step >= from) n.push_back(sim.interacting_ghosts());
    };
  };
  Simulation<Dim> whole(cfg);
  whole.run(record(whole, at, ghosts_whole), end);
  CheckpointData d;
  {
    Simulation<Dim> first(cfg);
    first.run(nullptr, 0, [&] {
      if (first.steps() < at) return false;
      first.save(d);
      return true;
    });
  }
  if (without_order) { // whole arrays in the order of the last sort, and no keys
    const std::vector<std::int64_t> order = d.ints.at("order");
    std::vector<std::size_t> by_key(order.size());
    for (std::size_t k = 0; k < by_key.size(); ++k) by_key[k] = k;
    std::sort(by_key.begin(), by_key.end(),
              [&](std::size_t a, std::size_t b) { return std::uint64_t(order[a]) < std::uint64_t(order[b]); });
    const auto sorted = [&](auto& v, std::size_t w) {
      auto out = v;
      for (std::size_t k = 0; k < by_key.size(); ++k)
        std::copy_n(v.begin() + std::ptrdiff_t(by_key[k] * w), w, out.begin() + std::ptrdiff_t(k * w));
      v = out;
    };
    for (auto& [name, v] : d.reals) sorted(v, name == "r" || name == "u" ? std::size_t(Dim) : 1);
    for (auto& [name, v] : d.ints) sorted(v, 1);
    ASSERT_EQ(d.ints.erase("order"), 1u);
    d.rows = Rows{};
  }
  write_checkpoint((std::filesystem::temp_directory_path() / "sloshsph_restart.h5").string(), d);
  Simulation<Dim> second(cfg, nullptr, true); // as `sloshsph restart` makes it: the fill not packed
  EXPECT_EQ(second.packing().iterations, 0);
  EXPECT_TRUE(second.restore(read_checkpoint((std::filesystem::temp_directory_path() / "sloshsph_restart.h5").string()))
                  .empty());
  second.run(record(second, at, ghosts_second), end);
  expect_same_state(whole, second);
  ASSERT_EQ(ghosts_whole.size(), std::size_t(end - at + 1));
  EXPECT_EQ(ghosts_whole, ghosts_second);
}
} // namespace

// Moving images in the disc, whose fill is packed against the wall before t = 0 (200 iterations):
// the restart does not pack again (its particles come from the checkpoint) and goes on bitwise.
TEST(Restart, BitwiseInADiscWithMovingImages) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  EXPECT_EQ(Simulation<2>(cfg).packing().iterations, 200);
  check_restart<2>(cfg, 60, 160);
}

// A box with a baffle open below 1 cm, swayed: each side's own wall particles and the plate's
// visibility test (neighbours/plate_view.hpp) go on bitwise from a checkpoint.
TEST(Restart, BitwiseThroughABaffle) {
  check_restart<2>(test_support::test_case("cases/test/baffle_2d.toml",
                                           {"motion_x.law=\"harmonic\"", "motion_x.amplitude=0.004",
                                            "motion_x.frequency=3.0", "motion_x.cycles=2", "end_time=0.1"}),
                   150, 400);
}

// Steps 2620 -> 2920 of the paper's 2D case are past the first impacts; at step 2620 the ghost
// ranges of the two runs differ (the previous list build was at step 2600).
TEST(Restart, Bitwise2DThroughImpacts) {
  check_restart<2>(test_support::test_case("cases/test/paper_2d_lowres.toml"), 2620, 2920);
}

// The tank on springs, with viscous damping and Coulomb friction: its state (z, w) and the
// acceleration its ghosts use come back from the checkpoint too (steps 300 -> 500, after the release).
TEST(Restart, Bitwise2DSpringMass) {
  check_restart<2>(
      test_support::test_case("cases/spring/oil_2d.toml", {"resolution.N=8", "motion.t_release=0.02",
                                                           "motion.damping_ratio=0.01", "motion.friction=0.02"}),
      300, 500);
}

TEST(Restart, Bitwise3D) {
  check_restart<3>(test_support::test_case("cases/test/hydrostatic_3d.toml", {"motion.law=\"release\""}), 15, 30);
}

// A tank that sways and pitches (motion_x, motion_pitch about a pivot; issue 55), with the dummy
// walls, and one that sways along y, rolls and yaws in 3D with the mirror ghosts: the frame's
// state comes from the time alone, so the checkpoint carries nothing new, and the runs continue
// bitwise through the turning body force and its Coriolis term.
TEST(Restart, Bitwise2DSwayingAndPitchingTank) {
  check_restart<2>(
      test_support::test_case("cases/test/pitch_2d.toml",
                              {"walls.model=\"dummy\"", "motion_x.law=\"harmonic\"", "motion_x.amplitude=0.02",
                               "motion_x.frequency=0.5", "motion_x.cycles=1", "motion_pitch.frequency=0.5"}),
      200, 400);
}

TEST(Restart, Bitwise3DSwayingRollingYawingTank) {
  check_restart<3>(
      test_support::test_case(
          "cases/test/hydrostatic_3d.toml",
          {"motion.pivot=[0.015, 0.015, 0.0]", "motion_y.law=\"harmonic\"", "motion_y.amplitude=0.002",
           "motion_y.frequency=5.0", "motion_y.cycles=1", "motion_roll.law=\"harmonic\"", "motion_roll.amplitude=2.0",
           "motion_roll.frequency=5.0", "motion_roll.cycles=1", "motion_yaw.law=\"harmonic\"",
           "motion_yaw.amplitude=5.0", "motion_yaw.frequency=5.0", "motion_yaw.cycles=1"}),
      100, 200);
}

// A checkpoint without the order keys (an older version's, written whole): the particles are in
// the order of their last sort, so the index stands in for the key and the run continues bitwise (steps 310 to
// 360 of the paper's 2D case cross the sorts at 325 and 350 and the release).
TEST(Restart, BitwiseFromACheckpointWithoutOrderKeys) {
  check_restart<2>(test_support::test_case("cases/test/paper_2d_lowres.toml"), 310, 360, true);
}

// On one process the order keys increase with the index over the whole range (owned particles by
// (cell, id), then the images by source and image), so rows sorted by key are the rows sorted by
// index: the keys that make the rows independent of an MPI split change no bit of one process.
template <int Dim> void expect_order_follows_index(const Config& cfg, long steps) {
  Simulation<Dim> sim(cfg);
  sim.run(nullptr, steps); // past a sort (every 25 steps) and a list build
  const auto& P = sim.particles();
  ASSERT_GT(P.n_wall(), 0u);
  for (std::size_t i = 1; i < P.size(); ++i) ASSERT_LT(P.order[i - 1], P.order[i]) << "index " << i;
  for (std::size_t g = P.wall_begin(); g < P.size(); ++g) ASSERT_GE(P.order[g], image_order_flag);
}
TEST(Restart, OrderKeysIncreaseWithTheIndexOnOneProcess) {
  expect_order_follows_index<2>(test_support::test_case("cases/test/paper_2d_lowres.toml"), 30);
  expect_order_follows_index<3>(test_support::test_case("cases/paper/oil_3d_N22.toml", {"resolution.N=6"}), 30);
}

// A checkpoint of an older version, without a power integral or the spring keys: the restore
// names what it lacked and restarts those from zero (main prints them as warnings).
TEST(Restart, MissingKeysAreNamed) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_3d.toml", {"motion.law=\"release\""});
  CheckpointData d;
  {
    Simulation<3> first(cfg);
    first.run(nullptr, 5);
    first.save(d);
  }
  const std::string lost = "I_" + std::string(power_names[0]);
  ASSERT_EQ(d.scalars.erase(lost), 1u);
  ASSERT_EQ(d.scalars.erase("tank_z"), 1u);
  Simulation<3> second(cfg);
  auto missing = second.restore(d);
  std::sort(missing.begin(), missing.end());
  std::vector<std::string> want{lost, "tank_z"};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(missing, want);
  EXPECT_EQ(second.budget().integrals()[0], 0.0);
}

// The command line: a signal mid-run writes a checkpoint and exits with 75; `restart` finishes
// the run, and its time series is byte for byte that of an uninterrupted run; its summary
// counts the wall time of both processes; its case.toml and derived.toml are those of the start.
TEST(Restart, SignalThenRestartFromTheCommandLine) {
  const CliRuns runs("sloshsph_signal", 1500);
  const fs::path& base = runs.base;
  const std::string &bin = runs.bin, &cs = runs.cs;
  runs.whole();
  // The signal path at a known step (--signal-at-step), then a real SIGTERM to a run that cannot
  // end before it comes (end_time = 1000 s).
  runs.cut(700);
  ASSERT_FALSE(HasFatalFailure());
  // It prints "motion:" once its handlers are in place.
  const std::string log = (base / "term.log").string();
  const std::string script = bin + " run " + cs + " --threads 1 --set end_time=1000 -o " + (base / "term").string() +
                             " 2>" + log + " & pid=$!; until grep -q ^motion: " + log +
                             "; do sleep 0.05; done; kill -TERM $pid; wait $pid; echo $? > " + (base / "rc").string();
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  std::ifstream rc(base / "rc");
  int code = -1;
  rc >> code;
  ASSERT_EQ(code, 75);
  ASSERT_FALSE(CheckpointStore((base / "term" / "checkpoints").string()).files().empty());
  ASSERT_FALSE(CheckpointStore((base / "cut" / "checkpoints").string()).files().empty());
  const std::string case_before = slurp(base / "cut" / "case.toml"),
                    derived_before = slurp(base / "cut" / "derived.toml");
  runs.restart_cut(1500);
  // The restart keeps the start's case.toml and t = 0 derived.toml.
  EXPECT_EQ(case_before, slurp(base / "cut" / "case.toml"));
  EXPECT_EQ(derived_before, slurp(base / "cut" / "derived.toml"));
  EXPECT_EQ(slurp(base / "whole" / "derived.toml"), derived_before);
  EXPECT_EQ(slurp(base / "whole" / "timeseries.csv"), slurp(base / "cut" / "timeseries.csv"));
  // The summary's wall time is the run's (both processes), the rate the restarted process's.
  const std::string summary = slurp(base / "cut" / "summary.md");
  EXPECT_NE(summary.find("all processes of the run; this one:"), std::string::npos) << summary;
  EXPECT_EQ(slurp(base / "whole" / "summary.md").find("all processes"), std::string::npos);
}

// A run begun by an earlier version, whose time series lacks a column added since (here
// n_ghosts, taken out of the file by hand): its restart appends the columns the file has, and
// the series is that of an uninterrupted run without the column.
TEST(Restart, ASeriesBegunWithFewerColumnsGoesOnWithThem) {
  const CliRuns runs("sloshsph_fewer_columns", 600);
  const fs::path& base = runs.base;
  runs.whole();
  runs.cut(300);
  ASSERT_FALSE(HasFatalFailure());
  // The text without the column `name`: its field in the names line and in every row, and its
  // line among the header's comments.
  auto without = [](const std::string& text, const std::string& name) {
    std::stringstream in(text);
    std::string line, out;
    std::size_t k = std::string::npos;
    for (bool first = true; std::getline(in, line); first = false) {
      if (!first && line.rfind("# " + name + " ", 0) == 0) continue;
      if (!first && (line.empty() || line[0] == '#')) {
        out += line + "\n";
        continue;
      }
      std::vector<std::string> f;
      std::stringstream fields(line);
      for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
      if (first) k = std::find(f.begin(), f.end(), name) - f.begin();
      std::string row;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (i != k) row += (row.empty() ? "" : ",") + f[i];
      out += row + "\n";
    }
    return out;
  };
  const fs::path cut = base / "cut" / "timeseries.csv";
  const std::string older = without(slurp(cut), "n_ghosts");
  ASSERT_NE(older, slurp(cut));
  std::ofstream(cut, std::ios::trunc) << older;
  runs.restart_cut(600);
  EXPECT_EQ(without(slurp(base / "whole" / "timeseries.csv"), "n_ghosts"), slurp(cut));
}

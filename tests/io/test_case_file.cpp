// The TOML case file: reading, defaults and presets, overrides, writing back, error messages,
// and every case shipped under cases/.
#include "io/case_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace sloshsph {
namespace {

namespace fs = std::filesystem;

#define EXPECT_HAS(message, part)                               \
  EXPECT_NE(std::string(message).find(part), std::string::npos) \
      << "message: " << (message) << "\nshould contain: " << (part)

// The smallest valid case: only the required keys. Its last table is [fill] (line 7): text
// appended by minimal_plus starts on line 9, in [fill] until a new table header.
constexpr std::string_view kMinimal = R"(dim = 2
end_time = 0.5

[resolution]
N = 22

[fill]
height = 0.03
)";

// Every key, none at its default, except scheme.wall_suction: a finite scheme.min_pressure and
// wall_suction = false are refused together (CaseFileErrors.OutOfRange), so `false` has its own
// round trip (ToTomlRoundTripsDefaultsAndCodeBuiltConfigs).
constexpr std::string_view kFull = R"(name = "full"
dim = 3
end_time = 1.25
threads = 4

[tank]
length = 0.2
width = 0.05
height = 0.08

[fill]
height = 0.04
contact_angle = 30.0
meniscus = false
block = true
block_min = [0.0, 0.01, 0]
block_max = [0.2, 0.04, 0.06]

[fluid]
preset = "custom"
rho0 = 1100.0
nu = 2e-5
surface_tension = 0.05

[resolution]
N = 33

[motion]
law = "constant"
acceleration = -4.5
frequency = 5.0
t_release = 0.1
amplitude = 0.02
envelope = "linear"
decay_time = 2.0
column = "acceleration"
after_table = "hold"
mass_ratio = 12.0
stiffness = 900.0
damping_ratio = 0.02
friction = 0.1

[walls]
type = "free_slip"
periodic = ["x"]

[initial]
flow = "standing_wave"
amplitude = 0.001

[scheme]
c0 = 55.0
kernel_radius = 3.0
C_S = 0.2
C_delta = 5.0
mu_T_cap = 0.2
delta_cap = 0.3
R_shift = 0.25
n_shift = 3.0
U_max = 1.5
shifting = false
density_diffusion = false
les = false
cfl_viscous = 0.05
cfl_acceleration = 0.25
cfl_sound = 0.5
cfl_diffusion = 0.4
ghost_tension_at_surface = true
min_pressure = -500.0
no_slip_continuity = true
ale_divergence = "difference"
pair_precision = "double"
shifting_per_step = false
neighbour_skin = 0.2
dt_max = 1e-4
gravity = 9.80665
fs_lambda_surface = 0.25
fs_lambda_interior = 0.8
fs_lambda_freeze = 0.6
fs_normal_angle = 20.0

[output]
directory = "out/full"
timeseries_interval = 0.001
snapshot_interval = 0.05
progress_interval = 5.0
checkpoint_interval = 0.5
checkpoint_wall_interval = 600.0
particle_powers = true
)";

// The message of the CaseError that parsing `text` throws ("" and a failure when none).
std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {},
                     const std::string& source = "cases/bad.toml") {
  try {
    parse_case(text, source, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CaseError for:\n" << text;
  return "";
}

// The minimal case with `extra` appended from line 9 on (keys of [fill], or new tables).
std::string minimal_plus(std::string_view extra) { return std::string(kMinimal) + std::string(extra); }

// Every field but case_file.
void expect_same(const Config& a, const Config& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.periodic, b.periodic);
  EXPECT_EQ(a.initial.flow, b.initial.flow);
  EXPECT_EQ(a.initial.amplitude, b.initial.amplitude);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.N, b.N);
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.fluid.preset, b.fluid.preset);
  EXPECT_EQ(a.fluid.rho0, b.fluid.rho0);
  EXPECT_EQ(a.fluid.nu, b.fluid.nu);
  EXPECT_EQ(a.fluid.surface_tension, b.fluid.surface_tension);
  EXPECT_EQ(a.tank.length, b.tank.length);
  EXPECT_EQ(a.tank.width, b.tank.width);
  EXPECT_EQ(a.tank.height, b.tank.height);
  EXPECT_EQ(a.tank.shape, b.tank.shape);
  EXPECT_EQ(a.tank.baffles, b.tank.baffles);
  EXPECT_EQ(a.fill.height, b.fill.height);
  EXPECT_EQ(a.fill.contact_angle, b.fill.contact_angle);
  EXPECT_EQ(a.fill.meniscus, b.fill.meniscus);
  EXPECT_EQ(a.fill.block, b.fill.block);
  EXPECT_EQ(a.fill.block_min, b.fill.block_min);
  EXPECT_EQ(a.fill.block_max, b.fill.block_max);
  EXPECT_EQ(a.motion.law, b.motion.law);
  EXPECT_EQ(a.motion.acceleration, b.motion.acceleration);
  EXPECT_EQ(a.motion.frequency, b.motion.frequency);
  EXPECT_EQ(a.motion.t_release, b.motion.t_release);
  EXPECT_EQ(a.motion.amplitude, b.motion.amplitude);
  EXPECT_EQ(a.motion.envelope, b.motion.envelope);
  EXPECT_EQ(a.motion.decay_time, b.motion.decay_time);
  EXPECT_EQ(a.motion.table_file, b.motion.table_file);
  EXPECT_EQ(a.motion.table_column, b.motion.table_column);
  EXPECT_EQ(a.motion.after_table, b.motion.after_table);
  EXPECT_EQ(a.motion.mass, b.motion.mass);
  EXPECT_EQ(a.motion.mass_ratio, b.motion.mass_ratio);
  EXPECT_EQ(a.motion.stiffness, b.motion.stiffness);
  EXPECT_EQ(a.motion.damping_ratio, b.motion.damping_ratio);
  EXPECT_EQ(a.motion.friction, b.motion.friction);
  EXPECT_EQ(a.motion.rotates(), b.motion.rotates());
  if (a.motion.rotates()) {
    EXPECT_EQ(a.motion.pivot, b.motion.pivot);
  }
  for (int k = 0; k < 5; ++k) { // an axis at rest writes no keys: its other values are not kept
    const AxisLawConfig &p = k < 2 ? a.motion.lateral[k] : a.motion.rotation[k - 2],
                        &q = k < 2 ? b.motion.lateral[k] : b.motion.rotation[k - 2];
    EXPECT_EQ(p.law, q.law);
    if (p.law == AxisLawKind::Rest) continue;
    EXPECT_EQ(p.amplitude, q.amplitude);
    EXPECT_EQ(p.frequency, q.frequency);
    EXPECT_EQ(p.t_start, q.t_start);
    EXPECT_EQ(p.cycles, q.cycles);
    EXPECT_EQ(p.table_file, q.table_file);
    EXPECT_EQ(p.table_column, q.table_column);
    EXPECT_EQ(p.after_table, q.after_table);
  }
  EXPECT_EQ(a.walls, b.walls);
  const SchemeConfig &s = a.scheme, &t = b.scheme;
  EXPECT_EQ(s.c0, t.c0);
  EXPECT_EQ(s.kernel_radius, t.kernel_radius);
  EXPECT_EQ(s.C_S, t.C_S);
  EXPECT_EQ(s.C_delta, t.C_delta);
  EXPECT_EQ(s.mu_T_cap, t.mu_T_cap);
  EXPECT_EQ(s.delta_cap, t.delta_cap);
  EXPECT_EQ(s.R_shift, t.R_shift);
  EXPECT_EQ(s.n_shift, t.n_shift);
  EXPECT_EQ(s.U_max, t.U_max);
  EXPECT_EQ(s.shifting, t.shifting);
  EXPECT_EQ(s.density_diffusion, t.density_diffusion);
  EXPECT_EQ(s.les, t.les);
  EXPECT_EQ(s.cfl_viscous, t.cfl_viscous);
  EXPECT_EQ(s.cfl_acceleration, t.cfl_acceleration);
  EXPECT_EQ(s.cfl_sound, t.cfl_sound);
  EXPECT_EQ(s.cfl_diffusion, t.cfl_diffusion);
  EXPECT_EQ(s.ghost_tension_at_surface, t.ghost_tension_at_surface);
  EXPECT_EQ(s.no_slip_continuity, t.no_slip_continuity);
  EXPECT_EQ(s.ale_divergence, t.ale_divergence);
  EXPECT_EQ(s.pair_precision, t.pair_precision);
  EXPECT_EQ(s.shifting_per_step, t.shifting_per_step);
  EXPECT_EQ(s.neighbour_skin, t.neighbour_skin);
  EXPECT_EQ(s.dt_max, t.dt_max);
  EXPECT_EQ(s.gravity, t.gravity);
  EXPECT_EQ(s.fs_lambda_surface, t.fs_lambda_surface);
  EXPECT_EQ(s.fs_lambda_interior, t.fs_lambda_interior);
  EXPECT_EQ(s.fs_lambda_freeze, t.fs_lambda_freeze);
  EXPECT_EQ(s.fs_normal_angle, t.fs_normal_angle);
  EXPECT_EQ(s.wall_suction, t.wall_suction);
  EXPECT_EQ(s.min_pressure, t.min_pressure);
  EXPECT_EQ(a.output.directory, b.output.directory);
  EXPECT_EQ(a.output.timeseries_interval, b.output.timeseries_interval);
  EXPECT_EQ(a.output.snapshot_interval, b.output.snapshot_interval);
  EXPECT_EQ(a.output.progress_interval, b.output.progress_interval);
  EXPECT_EQ(a.output.checkpoint_interval, b.output.checkpoint_interval);
  EXPECT_EQ(a.output.checkpoint_wall_interval, b.output.checkpoint_wall_interval);
  EXPECT_EQ(a.output.particle_powers, b.output.particle_powers);
}

// A fresh folder under the system's temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / (std::string("sloshsph_case_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, std::string_view text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------------
// Valid input.

TEST(CaseFile, FullFileSetsEveryField) {
  const Config c = parse_case(kFull, "cases/full.toml");
  EXPECT_EQ(c.case_file, "cases/full.toml");
  EXPECT_EQ(c.name, "full");
  EXPECT_EQ(c.dim, 3);
  EXPECT_EQ(c.end_time, 1.25);
  EXPECT_EQ(c.threads, 4);
  EXPECT_EQ(c.tank.length, 0.2);
  EXPECT_EQ(c.tank.width, 0.05);
  EXPECT_EQ(c.tank.height, 0.08);
  EXPECT_EQ(c.fill.height, 0.04);
  EXPECT_EQ(c.fill.contact_angle, 30.0);
  EXPECT_FALSE(c.fill.meniscus);
  EXPECT_TRUE(c.fill.block);
  EXPECT_EQ(c.fill.block_min, (std::vector<double>{0.0, 0.01, 0.0}));
  EXPECT_EQ(c.fill.block_max, (std::vector<double>{0.2, 0.04, 0.06}));
  EXPECT_EQ(c.fluid.preset, "custom");
  EXPECT_EQ(c.fluid.rho0, 1100.0);
  EXPECT_EQ(c.fluid.nu, 2e-5);
  EXPECT_EQ(c.fluid.surface_tension, 0.05);
  EXPECT_EQ(c.N, 33);
  EXPECT_EQ(c.motion.law, MotionLawKind::Constant);
  EXPECT_EQ(c.motion.acceleration, -4.5);
  EXPECT_EQ(c.motion.frequency, 5.0);
  EXPECT_EQ(c.motion.t_release, 0.1);
  EXPECT_EQ(c.motion.amplitude, 0.02);
  EXPECT_EQ(c.motion.envelope, EnvelopeKind::Linear);
  EXPECT_EQ(c.motion.decay_time, 2.0);
  EXPECT_EQ(c.motion.table_file, "");
  EXPECT_EQ(c.motion.table_column, TableColumn::Acceleration);
  EXPECT_EQ(c.motion.after_table, TableEnd::Hold);
  EXPECT_EQ(c.motion.mass, 0.0); // follows from stiffness and frequency (both may not be given)
  EXPECT_EQ(c.motion.mass_ratio, 12.0);
  EXPECT_EQ(c.motion.stiffness, 900.0);
  EXPECT_EQ(c.motion.damping_ratio, 0.02);
  EXPECT_EQ(c.motion.friction, 0.1);
  EXPECT_EQ(c.walls, WallType::FreeSlip);
  EXPECT_EQ(c.periodic, 1u); // x
  EXPECT_EQ(c.initial.flow, InitialFlow::StandingWave);
  EXPECT_EQ(c.initial.amplitude, 0.001);
  const SchemeConfig& s = c.scheme;
  EXPECT_EQ(s.c0, 55.0);
  EXPECT_EQ(s.kernel_radius, 3.0);
  EXPECT_EQ(s.C_S, 0.2);
  EXPECT_EQ(s.C_delta, 5.0);
  EXPECT_EQ(s.mu_T_cap, 0.2);
  EXPECT_EQ(s.delta_cap, 0.3);
  EXPECT_EQ(s.R_shift, 0.25);
  EXPECT_EQ(s.n_shift, 3.0);
  EXPECT_EQ(s.U_max, 1.5);
  EXPECT_FALSE(s.shifting);
  EXPECT_FALSE(s.density_diffusion);
  EXPECT_FALSE(s.les);
  EXPECT_EQ(s.cfl_viscous, 0.05);
  EXPECT_EQ(s.cfl_acceleration, 0.25);
  EXPECT_EQ(s.cfl_sound, 0.5);
  EXPECT_EQ(s.cfl_diffusion, 0.4);
  EXPECT_TRUE(s.ghost_tension_at_surface);
  EXPECT_TRUE(s.wall_suction);
  EXPECT_EQ(s.min_pressure, -500.0);
  EXPECT_TRUE(s.no_slip_continuity);
  EXPECT_EQ(s.ale_divergence, AleDivergence::Difference);
  EXPECT_EQ(s.pair_precision, PairPrecision::Double);
  EXPECT_FALSE(s.shifting_per_step);
  EXPECT_EQ(s.neighbour_skin, 0.2);
  EXPECT_EQ(s.dt_max, 1e-4);
  EXPECT_EQ(s.gravity, 9.80665);
  EXPECT_EQ(s.fs_lambda_surface, 0.25);
  EXPECT_EQ(s.fs_lambda_interior, 0.8);
  EXPECT_EQ(s.fs_lambda_freeze, 0.6);
  EXPECT_EQ(s.fs_normal_angle, 20.0);
  EXPECT_EQ(c.output.directory, "out/full");
  EXPECT_EQ(c.output.timeseries_interval, 0.001);
  EXPECT_EQ(c.output.snapshot_interval, 0.05);
  EXPECT_EQ(c.output.progress_interval, 5.0);
  EXPECT_EQ(c.output.checkpoint_interval, 0.5);
  EXPECT_EQ(c.output.checkpoint_wall_interval, 600.0);
  EXPECT_TRUE(c.output.particle_powers);
}

TEST(CaseFile, MinimalFileTakesTheDefaults) {
  const Config c = parse_case(kMinimal, "some/dir/my_case.toml");
  Config d;                            // the documented defaults
  d.name = "my_case";                  // the file's stem
  d.output.directory = "runs/my_case"; // runs/<name>
  d.end_time = 0.5;
  d.walls = WallType::NoSlip; // oil, the default preset
  expect_same(c, d);
  EXPECT_EQ(c.fluid.preset, "oil");
  EXPECT_EQ(c.motion.law, MotionLawKind::Release);
  EXPECT_EQ(c.case_file, "some/dir/my_case.toml");
}

TEST(CaseFile, NameSetsTheDefaultOutputDirectory) {
  const Config c = parse_case("name = \"tall\"\n" + std::string(kMinimal), "x.toml");
  EXPECT_EQ(c.name, "tall");
  EXPECT_EQ(c.output.directory, "runs/tall");
}

TEST(CaseFile, PresetsSetFluidAndWalls) {
  const Config water = parse_case(minimal_plus("[fluid]\npreset = \"water\"\n"), "w.toml");
  EXPECT_EQ(water.fluid.rho0, 1000.0);
  EXPECT_EQ(water.fluid.nu, 1e-6);
  EXPECT_EQ(water.fluid.surface_tension, 0.072);
  EXPECT_EQ(water.walls, WallType::FreeSlip);

  const Config oil = parse_case(minimal_plus("[fluid]\npreset = \"oil\"\n"), "o.toml");
  EXPECT_EQ(oil.fluid.rho0, 900.0);
  EXPECT_EQ(oil.fluid.nu, 5e-5);
  EXPECT_EQ(oil.fluid.surface_tension, 0.03);
  EXPECT_EQ(oil.walls, WallType::NoSlip);

  // Explicit keys override the preset; the walls can be chosen either way.
  const Config w2 =
      parse_case(minimal_plus("[fluid]\npreset = \"water\"\nnu = 2e-6\n[walls]\ntype = \"no_slip\"\n"), "w2.toml");
  EXPECT_EQ(w2.fluid.rho0, 1000.0);
  EXPECT_EQ(w2.fluid.nu, 2e-6);
  EXPECT_EQ(w2.walls, WallType::NoSlip);

  const Config custom = parse_case(minimal_plus("[fluid]\npreset = \"custom\"\nrho0 = 800\nnu = 1e-5\n"), "c.toml");
  EXPECT_EQ(custom.fluid.rho0, 800.0); // an integer is accepted where a float is expected
  EXPECT_EQ(custom.fluid.nu, 1e-5);
  EXPECT_EQ(custom.walls, WallType::NoSlip);
}

TEST(CaseFile, EndPeriodsCountsPeriodsOfTheMotion) {
  const std::string text = R"(dim = 2
end_periods = 3.0
[fill]
height = 0.03
[resolution]
N = 12
[motion]
frequency = 6.51
)";
  const Config c = parse_case(text, "p.toml");
  EXPECT_DOUBLE_EQ(c.end_time, 3.0 / 6.51);
}

TEST(CaseFile, BlockFillIn2D) {
  const Config c =
      parse_case(minimal_plus("block = true\nblock_min = [0.0, 0.0]\nblock_max = [0.03, 0.06]\n"), "b.toml");
  EXPECT_TRUE(c.fill.block);
  EXPECT_EQ(c.fill.block_max, (std::vector<double>{0.03, 0.06}));
}

TEST(CaseFile, LoadCaseReadsAFileAndResolvesTheMotionTable) {
  TempDir dir;
  dir.write("data/law.csv", "t,z\n0,0\n1,0\n");
  const fs::path file = dir.write("sub/table_case.toml", minimal_plus("[motion]\nlaw = \"table\"\n"
                                                                      "file = \"../data/law.csv\"\n"));
  const Config c = load_case(file.string());
  EXPECT_EQ(c.case_file, file.string());
  EXPECT_EQ(c.name, "table_case");
  EXPECT_EQ(c.motion.law, MotionLawKind::Table);
  EXPECT_EQ(c.motion.table_column, TableColumn::Displacement);
  EXPECT_TRUE(fs::path(c.motion.table_file).is_absolute());
  EXPECT_TRUE(fs::equivalent(c.motion.table_file, dir.path() / "data" / "law.csv"));

  // Written back and read from elsewhere, the table is still found.
  const fs::path copy = dir.write("elsewhere/copy.toml", to_toml(c));
  const Config back = load_case(copy.string());
  expect_same(back, c);
}

TEST(CaseFile, LoadCaseNamesAMissingFile) {
  try {
    load_case("/nonexistent/dir/none.toml");
    FAIL() << "no error";
  } catch (const CaseError& e) {
    EXPECT_HAS(e.what(), "/nonexistent/dir/none.toml");
    EXPECT_HAS(e.what(), "no such file");
  }
  TempDir dir;
  EXPECT_THROW(load_case(dir.path().string()), CaseError);
}

// ---------------------------------------------------------------------------------------------
// Command-line overrides.

TEST(CaseFile, OverridesChangeValues) {
  const Config c = parse_case(kMinimal, "cases/o.toml",
                              {"resolution.N=33", "fluid.preset=water", "scheme.c0 = 50", "scheme.les=false",
                               "name=run7", "output.snapshot_interval=0", "dim=3", "tank.width=0.05",
                               "motion.law=\"rest\"", "fill.block_min=[0.0, 0.0, 0.0]"});
  EXPECT_EQ(c.N, 33);
  EXPECT_EQ(c.fluid.preset, "water");
  EXPECT_EQ(c.fluid.rho0, 1000.0);
  EXPECT_EQ(c.walls, WallType::FreeSlip);
  EXPECT_EQ(c.scheme.c0, 50.0);
  EXPECT_FALSE(c.scheme.les);
  EXPECT_EQ(c.name, "run7");
  EXPECT_EQ(c.output.directory, "runs/run7");
  EXPECT_EQ(c.output.snapshot_interval, 0.0);
  EXPECT_EQ(c.dim, 3);
  EXPECT_EQ(c.tank.width, 0.05);
  EXPECT_EQ(c.motion.law, MotionLawKind::Rest);
  EXPECT_EQ(c.fill.block_min, (std::vector<double>{0, 0, 0}));

  // Quoted and bare strings are the same; a number given to a string key is taken as text.
  EXPECT_EQ(parse_case(kMinimal, "o.toml", {"fluid.preset=\"water\""}).fluid.preset, "water");
  EXPECT_EQ(parse_case(kMinimal, "o.toml", {"output.directory=runs/a b"}).output.directory, "runs/a b");
  EXPECT_EQ(parse_case(kMinimal, "o.toml", {"name=2024"}).name, "2024");
  // An override of end_periods replaces the file's end_time.
  EXPECT_DOUBLE_EQ(parse_case(kMinimal, "o.toml", {"end_periods=2"}).end_time, 2.0 / 6.51);
}

TEST(CaseFile, BadOverridesAreRejected) {
  std::string m = error_of(kMinimal, {"scheme.c0=abc"});
  EXPECT_HAS(m, "command-line override 'scheme.c0=abc'");
  EXPECT_HAS(m, "key 'scheme.c0'");
  EXPECT_HAS(m, "expected a floating-point number, got string");

  m = error_of(kMinimal, {"scheme.c0=-1"});
  EXPECT_HAS(m, "command-line override 'scheme.c0=-1': key 'scheme.c0' = -1: must be > 0");

  m = error_of(kMinimal, {"resolution.N=33.5"});
  EXPECT_HAS(m, "command-line override 'resolution.N=33.5'");
  EXPECT_HAS(m, "expected an integer, got floating-point number");

  m = error_of(kMinimal, {"scheme.cs=0.2"});
  EXPECT_HAS(m, "command-line override 'scheme.cs=0.2'");
  EXPECT_HAS(m, "unknown key 'scheme.cs'");

  m = error_of(kMinimal, {"nosuch.key=1"});
  EXPECT_HAS(m, "command-line override 'nosuch.key=1'");
  EXPECT_HAS(m, "unknown key 'nosuch'");

  m = error_of(kMinimal, {"resolution.N"});
  EXPECT_HAS(m, "command-line override 'resolution.N'");
  EXPECT_HAS(m, "section.key=value");

  m = error_of(kMinimal, {"resolution.N="});
  EXPECT_HAS(m, "command-line override 'resolution.N='");

  m = error_of(kMinimal, {"dim.x=1"});
  EXPECT_HAS(m, "command-line override 'dim.x=1'");
  EXPECT_HAS(m, "not a table");

  m = error_of(kMinimal, {"fill.height=0.1"});
  EXPECT_HAS(m, "command-line override 'fill.height=0.1'");
  EXPECT_HAS(m, "must be <= tank.height");
}

// ---------------------------------------------------------------------------------------------
// Writing back.

TEST(CaseFile, ToTomlRoundTripsAFullCase) {
  const Config c = parse_case(kFull, "cases/full.toml");
  const std::string text = to_toml(c);
  const Config back = parse_case(text, "written.toml");
  expect_same(back, c);
  // Every key is written, defaults included.
  for (const char* key : {"threads =", "contact_angle =", "block_min =", "surface_tension =", "decay_time =",
                          "column =", "fs_normal_angle =", "progress_interval =", "[walls]"})
    EXPECT_HAS(text, key);
}

TEST(CaseFile, ToTomlRoundTripsDefaultsAndCodeBuiltConfigs) {
  const Config minimal = parse_case(kMinimal, "cases/minimal.toml");
  expect_same(parse_case(to_toml(minimal), "again.toml"), minimal);

  // A Config built in code, with values whose decimal form is long.
  Config c;
  c.name = "odd \"name\" \\ with\ttab";
  c.end_time = 26.25 / 6.51;
  c.fluid.nu = 1.0 / 3.0 * 1e-5;
  c.scheme.c0 = 1e20;
  c.scheme.dt_max = 5e-7;
  c.motion.acceleration = -0.0;
  c.fill.height = 0.06;
  c.scheme.min_pressure = -1.0 / 3.0 * 1e3;
  const Config back = parse_case(to_toml(c), "code.toml");
  expect_same(back, c);
  // The paper's uncut state equation (3), -inf, is written as no key at all.
  EXPECT_EQ(to_toml(minimal).find("min_pressure"), std::string::npos);

  Config no_suction = minimal; // the one key kFull cannot set off its default
  no_suction.scheme.wall_suction = false;
  expect_same(parse_case(to_toml(no_suction), "no_suction.toml"), no_suction);
}

// Issue 56, item 7: a name with a newline was written into a comment line of case.toml, which
// then did not parse back (nor did the checkpoints, so restart failed). Every string key, and the
// case file's path (a comment), written by to_toml reads back equal whatever it holds.
TEST(CaseFile, ToTomlRoundTripsEveryStringWhateverItHolds) {
  const std::vector<std::string> nasty = {"two\nlines",
                                          "cr\rlf\r\n",
                                          "quote \" and ' and \"\"\" and '''",
                                          "back\\slash \\n \\u0041 \\",
                                          "tab\there",
                                          "# not a comment",
                                          "] [x] = 1",
                                          "unicode: \u00e9 \u2202 \u65e5\u672c \U0001F600",
                                          "control \x01\x1f\x7f",
                                          "trailing newline\n",
                                          "=",
                                          " spaced "};
  for (const std::string& s : nasty) {
    Config c;
    c.name = s;
    c.case_file = "cases/" + s + ".toml";
    c.output.directory = "runs/" + s;
    c.motion.table_file = "/data/" + s + ".csv";
    const std::string text = to_toml(c);
    Config back;
    try {
      back = parse_case(text, "written.toml");
    } catch (const CaseError& e) {
      ADD_FAILURE() << "'" << s << "': " << e.what() << "\n" << text.substr(0, 300);
      continue;
    }
    expect_same(back, c);
    // Through a command-line override, as main builds --output and restart's folder.
    const Config over =
        parse_case(kMinimal, "o.toml", {"output.directory=" + toml_string(s), "name=" + toml_string(s)});
    EXPECT_EQ(over.output.directory, s);
    EXPECT_EQ(over.name, s);
  }
}

// A string TOML cannot hold (not UTF-8: from an override, as a TOML file is checked by its
// parser) or that a file name or message would cut short (a NUL) is refused where it is given.
TEST(CaseFileErrors, StringsMustBeUtf8WithoutNul) {
  std::string m = error_of(kMinimal, {"name=caf\xe9"});
  EXPECT_HAS(m, "command-line override 'name=caf\\xE9': key 'name' = \"caf\\xE9\": is not valid UTF-8");
  m = error_of(minimal_plus("[output]\ndirectory = \"runs/a\\u0000b\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:10:1: key 'output.directory' = \"runs/a\\x00b\": must not contain a NUL character");
  EXPECT_EQ(m.find('\0'), std::string::npos);
}

// Issue 56, item 10: /dev/zero as the case file was read for ever; a FIFO without a writer
// blocks in open(). Neither is opened; a regular file over the limit is not read whole.
TEST(CaseFileErrors, LoadCaseRefusesWhatIsNotARegularFileOrTooLarge) {
  TempDir dir;
  const fs::path fifo = dir.path() / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), fifo.string()}) {
    try {
      load_case(path);
      ADD_FAILURE() << path << ": no error";
    } catch (const CaseError& e) {
      EXPECT_HAS(e.what(), path + ": is not a regular file (a device, a FIFO or a socket)");
    }
  }
  const fs::path big =
      dir.write("big.toml", std::string(kMinimal) + "#" + std::string(max_case_file_bytes, 'x') + "\n");
  try {
    load_case(big.string());
    ADD_FAILURE() << "no error for a file of " << fs::file_size(big) << " bytes";
  } catch (const CaseError& e) {
    EXPECT_HAS(e.what(), big.string() + ": larger than 4 MiB, too large for a case file");
  }
  // A motion table that is not a regular file is named for what it is, not "no such file".
  const std::string m = error_of(minimal_plus("[motion]\nlaw = \"table\"\nfile = \"/dev/zero\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:11:1: key 'motion.file' = \"/dev/zero\": '/dev/zero' is not a regular file");
}

TEST(CaseFile, ToTomlOfWaterKeepsItsWalls) {
  const Config c = parse_case(minimal_plus("[fluid]\npreset = \"water\"\n[walls]\ntype = \"no_slip\"\n"), "w.toml");
  const Config back = parse_case(to_toml(c), "w2.toml");
  EXPECT_EQ(back.walls, WallType::NoSlip);
  expect_same(back, c);
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the file, the line and the full key.

TEST(CaseFileErrors, UnknownKey) {
  const std::string text = minimal_plus("\n[scheme]\nc0 = 40.0\ncs = 0.18\n");
  // line 10 is "[scheme]", line 12 "cs = 0.18"
  const std::string m = error_of(text);
  EXPECT_HAS(m, "cases/bad.toml:12:1: unknown key 'scheme.cs'");
  EXPECT_HAS(m, "known keys in [scheme]: c0, kernel_radius, C_S");
  EXPECT_HAS(m, "did you mean 'C_S'?");
}

TEST(CaseFileErrors, UnknownTopLevelKeyAndTable) {
  std::string m = error_of("dim = 2\nend_tim = 1.0\n");
  EXPECT_HAS(m, "cases/bad.toml:2:1: unknown key 'end_tim'");
  EXPECT_HAS(m, "did you mean 'end_time'?");

  m = error_of(minimal_plus("[resolutoin]\nN = 3\n"));
  EXPECT_HAS(m, "cases/bad.toml:9:1: unknown key 'resolutoin'");
  EXPECT_HAS(m, "did you mean 'resolution'?");

  // A top-level key written after a table header belongs to that table.
  m = error_of(minimal_plus("end_periods = 3\n"));
  EXPECT_HAS(m, "cases/bad.toml:9:1: unknown key 'fill.end_periods'");
  EXPECT_HAS(m, "top-level keys go before the first [table] header");

  // The first unknown key in the file is reported, whatever the order of the tables.
  m = error_of(minimal_plus("[tank]\nlenght = 1\n[fluid]\nrho = 1\n"));
  EXPECT_HAS(m, ":10:1: unknown key 'tank.lenght'");
}

TEST(CaseFileErrors, MissingRequiredKey) {
  std::string m = error_of("end_time = 1.0\n[fill]\nheight = 0.03\n[resolution]\nN = 22\n");
  EXPECT_HAS(m, "cases/bad.toml:1:1: missing required key 'dim'");

  m = error_of("dim = 2\nend_time = 1.0\n\n[fill]\ncontact_angle = 30.0\n[resolution]\nN = 22\n");
  EXPECT_HAS(m, "cases/bad.toml:4:1: missing required key 'fill.height'");

  m = error_of("dim = 2\nend_time = 1.0\n[fill]\nheight = 0.03\n");
  EXPECT_HAS(m, "cases/bad.toml:1:1: missing required key 'resolution.N'");
  EXPECT_HAS(m, "no [resolution] table");

  m = error_of("dim = 2\n[fill]\nheight = 0.03\n[resolution]\nN = 22\n");
  EXPECT_HAS(m, "cases/bad.toml:1:1: missing required key 'end_time' (or end_periods)");

  m = error_of(minimal_plus("[fluid]\npreset = \"custom\"\nnu = 1e-6\n"));
  EXPECT_HAS(m, "cases/bad.toml:9:1: missing required key 'fluid.rho0'");
}

TEST(CaseFileErrors, WrongType) {
  const std::string text = minimal_plus("\n[fluid]\npreset = \"oil\"\nnu = \"5e-5\"\n");
  const std::string m = error_of(text);
  EXPECT_HAS(m, "cases/bad.toml:12:1: key 'fluid.nu': expected a floating-point number, got string");

  EXPECT_HAS(error_of("dim = 2.0\n"), "cases/bad.toml:1:1: key 'dim': expected an integer, got floating-point number");
  EXPECT_HAS(error_of(minimal_plus("meniscus = 1\n")), "cases/bad.toml:9:1: key 'fill.meniscus': expected a boolean");
  EXPECT_HAS(error_of("tank = 3\n" + std::string(kMinimal)), "cases/bad.toml:1:1: key 'tank': expected a table");
  // A wrong element of an array is named with its index and its own column.
  EXPECT_HAS(error_of(minimal_plus("block_min = [0.0, \"a\"]\n")),
             "cases/bad.toml:9:19: key 'fill.block_min[1]': expected a floating-point number, got string");
}

TEST(CaseFileErrors, OutOfRange) {
  std::string m = error_of(minimal_plus("[scheme]\nc0 = -1\n"));
  EXPECT_HAS(m, "cases/bad.toml:10:1: key 'scheme.c0' = -1: must be > 0");

  m = error_of(minimal_plus("[motion]\nafter_table = \"extrapolate\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:10:1: key 'motion.after_table' = \"extrapolate\": must be one of \"error\", \"hold\"");

  m = error_of(minimal_plus("[motion]\nlaw = \"swing\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:10:1: key 'motion.law' = \"swing\": must be one of \"rest\", \"constant\"");

  EXPECT_HAS(error_of("dim = 4\n"), "cases/bad.toml:1:1: key 'dim' = 4: must be 2 or 3");
  EXPECT_HAS(error_of(std::string(kMinimal).replace(kMinimal.find("22"), 2, "3")),
             "cases/bad.toml:5:1: key 'resolution.N' = 3: must be >= 4");
  EXPECT_HAS(error_of(minimal_plus("contact_angle = 95\n")), "key 'fill.contact_angle' = 95");
  EXPECT_HAS(error_of(minimal_plus("[output]\nprogress_interval = 0\n")),
             "key 'output.progress_interval' = 0: must be > 0");
  EXPECT_HAS(error_of(minimal_plus("[scheme]\nc0 = nan\n")), "key 'scheme.c0' = nan: must be finite");
  EXPECT_HAS(error_of(minimal_plus("[walls]\ntype = \"slip\"\n")), "key 'walls.type' = \"slip\"");
  EXPECT_HAS(error_of(minimal_plus("[fluid]\npreset = \"honey\"\n")), "key 'fluid.preset' = \"honey\"");
  EXPECT_HAS(error_of(minimal_plus("[scheme]\nmin_pressure = 10.0\n")),
             "key 'scheme.min_pressure' = 10: must be <= 0 Pa");
  EXPECT_HAS(error_of(minimal_plus("[scheme]\nwall_suction = false\nmin_pressure = 0.0\n")),
             "scheme.wall_suction = false are two different cuts");
}

// tank.shape and [[tank.baffles]] (issue 55): read, defaults that follow (no meniscus), written
// back as an inline array of tables that reads back equal.
TEST(CaseFile, TankShapesAndBaffles) {
  const std::string dummy = "[walls]\nmodel = \"dummy\"\n";
  const Config cyl =
      parse_case(minimal_plus(dummy + "[tank]\nshape = \"cylinder\"\nlength = 0.06\nheight = 0.06\n"), "c.toml");
  EXPECT_EQ(cyl.tank.shape, TankShape::Cylinder);
  EXPECT_FALSE(cyl.fill.meniscus); // drawn at a box's faces only
  EXPECT_TRUE(cyl.tank.baffles.empty());
  expect_same(parse_case(to_toml(cyl), "c2.toml"), cyl);

  const std::string baffles =
      "dim = 3\nend_time = 0.5\n[resolution]\nN = 12\n[fill]\nheight = 0.03\n" + dummy +
      "[tank]\nlength = 0.2\nwidth = 0.05\n"
      "[[tank.baffles]]\nx = 0.05\nthickness = 0.004\nhole_z = [0.0, 0.01]\n"
      "[[tank.baffles]]\nx = 0.12\nthickness = 0.005\nhole_z = [0.02, 0.06]\nhole_y = [0.01, 0.02]\n"
      "[[tank.baffles]]\nx = 0.15\nthickness = 0.003\n";
  const Config b = parse_case(baffles, "b.toml");
  ASSERT_EQ(b.tank.baffles.size(), 3u);
  EXPECT_EQ(b.tank.shape, TankShape::Box);
  EXPECT_EQ(b.tank.baffles[0], (BaffleConfig{0.05, 0.004, {0.0, 0.01}, {}}));
  EXPECT_EQ(b.tank.baffles[1], (BaffleConfig{0.12, 0.005, {0.02, 0.06}, {0.01, 0.02}}));
  EXPECT_EQ(b.tank.baffles[2], (BaffleConfig{0.15, 0.003, {}, {}}));
  EXPECT_FALSE(b.fill.meniscus);
  const std::string text = to_toml(b);
  EXPECT_HAS(text, "baffles = [{x = 0.05, thickness = 0.004, hole_z = [0.0, 0.01]}, {x = 0.12");
  expect_same(parse_case(text, "b2.toml"), b);
  // An override gives the whole array, as TOML.
  const Config o = parse_case(baffles, "b.toml", {"tank.baffles=[{x = 0.1, thickness = 0.004}]"});
  ASSERT_EQ(o.tank.baffles.size(), 1u);
  EXPECT_EQ(o.tank.baffles[0].x, 0.1);
  // The plain box is today's: no baffles, the meniscus on.
  const Config box = parse_case(kMinimal, "m.toml");
  EXPECT_EQ(box.tank.shape, TankShape::Box);
  EXPECT_TRUE(box.tank.baffles.empty());
  EXPECT_TRUE(box.fill.meniscus);
}

TEST(CaseFile, LateralMotion) {
  // No [motion_x] or [motion_y] unless the tank translates: every other run's effective case is
  // the one it was.
  const Config still = parse_case(kMinimal, "m.toml");
  EXPECT_FALSE(still.motion.translates());
  EXPECT_EQ(to_toml(still).find("[motion_x]"), std::string::npos);
  EXPECT_EQ(to_toml(still).find("[motion_y]"), std::string::npos);
  const std::string sway =
      "dim = 3\nend_time = 0.5\n[resolution]\nN = 12\n[fill]\nheight = 0.03\n[tank]\nwidth = 0.05\n"
      "[motion_y]\nlaw = \"harmonic\"\namplitude = 0.002\nfrequency = 3.5\ncycles = 2.5\n"
      "t_start = 0.1\n";
  const Config c = parse_case(sway, "s.toml");
  EXPECT_TRUE(c.motion.translates());
  EXPECT_EQ(c.motion.lateral[1].law, AxisLawKind::Harmonic);
  EXPECT_EQ(c.motion.lateral[1].amplitude, 0.002);
  EXPECT_EQ(c.motion.lateral[1].frequency, 3.5);
  EXPECT_EQ(c.motion.lateral[1].cycles, 2.5);
  EXPECT_EQ(c.motion.lateral[1].t_start, 0.1);
  EXPECT_EQ(c.motion.lateral[0].law, AxisLawKind::Rest);
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("[motion_y]\nlaw = \"harmonic\""), std::string::npos) << text;
  EXPECT_EQ(text.find("[motion_x]"), std::string::npos);
  expect_same(parse_case(text, "s2.toml"), c);
}

TEST(CaseFile, RotatingTank) {
  const Config still = parse_case(kMinimal, "m.toml");
  EXPECT_FALSE(still.motion.rotates());
  EXPECT_EQ(to_toml(still).find("pivot"), std::string::npos);
  const std::string turn =
      "dim = 3\nend_time = 0.5\n[resolution]\nN = 12\n[fill]\nheight = 0.03\n[tank]\nwidth = 0.05\n"
      "[motion]\nlaw = \"rest\"\npivot = [0.05, 0.025, 0.0]\n"
      "[motion_roll]\nlaw = \"harmonic\"\namplitude = 3.0\nfrequency = 2.0\n"
      "[motion_yaw]\nlaw = \"harmonic\"\namplitude = 1.5\nfrequency = 1.0\ncycles = 0.5\n";
  const Config c = parse_case(turn, "r.toml");
  EXPECT_TRUE(c.motion.rotates());
  EXPECT_EQ(c.motion.rotation[0].law, AxisLawKind::Harmonic);
  EXPECT_EQ(c.motion.rotation[0].amplitude, 3.0);
  EXPECT_EQ(c.motion.rotation[1].law, AxisLawKind::Rest);
  EXPECT_EQ(c.motion.rotation[2].cycles, 0.5);
  EXPECT_EQ(c.motion.pivot, (std::vector<double>{0.05, 0.025, 0.0}));
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("pivot = [0.05, 0.025, 0.0]"), std::string::npos) << text;
  EXPECT_NE(text.find("[motion_roll]\nlaw = \"harmonic\""), std::string::npos) << text;
  EXPECT_EQ(text.find("[motion_pitch]"), std::string::npos);
  expect_same(parse_case(text, "r2.toml"), c);
}

TEST(CaseFileErrors, RotatingTank) {
  EXPECT_HAS(error_of(minimal_plus("[motion_pitch]\nlaw = \"harmonic\"\n")),
             "missing required key 'motion.pivot' (required when the tank turns: the point it turns about)");
  EXPECT_HAS(error_of(minimal_plus("[motion]\npivot = [0.05, 0.0]\n[motion_roll]\nlaw = \"harmonic\"\n")),
             "key 'motion_roll.law' = \"harmonic\": is for dim = 3 (a 2D tank turns about y only: motion_pitch)");
  EXPECT_HAS(error_of(minimal_plus("[motion]\npivot = [0.05]\n[motion_pitch]\nlaw = \"harmonic\"\n")),
             "cases/bad.toml:10:1: key 'motion.pivot': expected 2 numbers, the point's x, z (m)");
}

TEST(CaseFileErrors, LateralMotion) {
  EXPECT_HAS(error_of(minimal_plus("[motion_y]\nlaw = \"harmonic\"\n")),
             "key 'motion_y.law' = \"harmonic\": is for dim = 3 (a 2D tank moves in x and z)");
  EXPECT_HAS(
      error_of(minimal_plus("[motion_x]\nlaw = \"harmonic\"\ncycles = 0.7\n")),
      "cases/bad.toml:11:1: key 'motion_x.cycles' = 0.7: must be 0 (to the end of the run) or a multiple of 1/2");
  EXPECT_HAS(error_of(minimal_plus("[motion_x]\nlaw = \"sway\"\n")),
             "key 'motion_x.law' = \"sway\": must be one of \"rest\", \"harmonic\", \"table\"");
  EXPECT_HAS(error_of(minimal_plus("[motion]\nlaw = \"spring_mass\"\n[motion_x]\nlaw = \"harmonic\"\n")),
             "key 'motion_x.law' = \"harmonic\": a spring-mounted tank moves vertically only");
  EXPECT_HAS(error_of(minimal_plus("[motion_x]\nlaw = \"table\"\n")),
             "missing required key 'motion_x.file' (required when motion_x.law = \"table\")");
}

TEST(CaseFileErrors, TankShapesAndBaffles) {
  const std::string dummy = "[walls]\nmodel = \"dummy\"\n";
  const std::string cyl = "[tank]\nshape = \"cylinder\"\nlength = 0.06\nheight = 0.06\n";
  EXPECT_HAS(error_of(minimal_plus("[tank]\nshape = \"sphere\"\n")),
             "cases/bad.toml:10:1: key 'tank.shape' = \"sphere\": must be one of \"box\", \"cylinder\"");
  EXPECT_HAS(
      error_of(minimal_plus(dummy + "[tank]\nshape = \"cylinder\"\nlength = 0.06\nheight = 0.05\n")),
      "cases/bad.toml:14:1: key 'tank.height' = 0.05: must equal tank.length = 0.06 for tank.shape = \"cylinder\"");
  // Mirror ghosts need a box: at walls.model when given, else at the shape.
  EXPECT_HAS(error_of(minimal_plus(cyl)),
             "cases/bad.toml:10:1: key 'tank.shape' = \"cylinder\": mirror ghosts need "
             "the plane walls of a box: tank.shape = \"cylinder\" needs walls.model = \"dummy\"");
  EXPECT_HAS(error_of(minimal_plus("[walls]\nmodel = \"mirror\"\n" + cyl)), "cases/bad.toml:10:1: key 'walls.model'");
  EXPECT_HAS(error_of(minimal_plus("meniscus = true\n" + dummy + cyl)),
             "cases/bad.toml:9:1: key 'fill.meniscus' = true: the static meniscus is drawn at the box's faces only");
  // Baffles go in a box or a cylinder (not a mesh tank, which has its own walls).
  const Config in_cylinder = parse_case(
      minimal_plus("meniscus = false\n" + dummy + cyl + "[[tank.baffles]]\nx = 0.03\nthickness = 0.004\n"), "c.toml");
  EXPECT_EQ(in_cylinder.tank.shape, TankShape::Cylinder);
  ASSERT_EQ(in_cylinder.tank.baffles.size(), 1u);
  // A baffle's keys, each at its line.
  const std::string plate = dummy + "[tank]\nlength = 0.1\n[[tank.baffles]]\n";
  EXPECT_HAS(error_of(minimal_plus(plate + "x = 0.05\nthickness = 0.004\nhole = [0.0, 0.01]\n")),
             "cases/bad.toml:16:1: key 'tank.baffles[0].hole': unknown key (known keys of a baffle: x, thickness");
  EXPECT_HAS(error_of(minimal_plus(plate + "thickness = 0.004\n")),
             "cases/bad.toml:13:1: key 'tank.baffles[0]': missing required key 'x'");
  EXPECT_HAS(error_of(minimal_plus(plate + "x = 0.099\nthickness = 0.004\n")),
             "cases/bad.toml:14:1: key 'tank.baffles[0].x' = 0.099: must leave the plate inside the tank");
  EXPECT_HAS(error_of(minimal_plus(plate + "x = 0.05\nthickness = -0.004\n")),
             "cases/bad.toml:15:1: key 'tank.baffles[0].thickness' = -0.004: must be > 0");
  EXPECT_HAS(error_of(minimal_plus(plate + "x = 0.05\nthickness = 0.004\nhole_z = [0.02, 0.01]\n")),
             "key 'tank.baffles[0].hole_z[1]' = 0.01: must be > 0.02 and <= 0.06");
  EXPECT_HAS(
      error_of(minimal_plus(plate + "x = 0.05\nthickness = 0.004\nhole_z = [0.0, 0.01]\nhole_y = [0.0, 0.01]\n")),
      "key 'tank.baffles[0].hole_y': is for dim = 3");
  EXPECT_HAS(
      error_of(minimal_plus(plate + "x = 0.05\nthickness = 0.004\n[[tank.baffles]]\nx = 0.052\nthickness = 0.004\n")),
      "cases/bad.toml:17:1: key 'tank.baffles[1].x' = 0.052: must put the plate after the one before it (x = "
      "0.05, thickness = 0.004)");
  // Thinner than the lattice spacing (N = 22, dr = 1.36 mm): found in validate, named at its line.
  EXPECT_HAS(error_of(minimal_plus(plate + "x = 0.05\nthickness = 0.001\n")),
             "cases/bad.toml:15:1: key 'tank.baffles[0].thickness' = 0.001: must be > the lattice spacing along x");
  EXPECT_HAS(error_of(minimal_plus("[tank]\nbaffles = 3\n")), "key 'tank.baffles': expected an array of tables");
  // Moving images serve closed baffles in a box; an opening or a cylinder needs dummy walls.
  const std::string image_plate = "[walls]\nmodel = \"image\"\n[tank]\nlength = 0.1\n[[tank.baffles]]\n";
  const Config closed = parse_case(minimal_plus(image_plate + "x = 0.05\nthickness = 0.004\n"), "i.toml");
  EXPECT_EQ(closed.wall_model, WallModelKind::Image);
  EXPECT_EQ(packing_iterations(closed), 0); // a box: not packed
  EXPECT_HAS(error_of(minimal_plus(image_plate + "x = 0.05\nthickness = 0.004\nhole_z = [0.0, 0.01]\n")),
             "key 'walls.model' = \"image\": moving images serve baffles without an opening (hole_z) in a box only");
  EXPECT_HAS(error_of(minimal_plus("meniscus = false\n[walls]\nmodel = \"image\"\n" + cyl +
                                   "[[tank.baffles]]\nx = 0.03\nthickness = 0.004\n")),
             "these tank.baffles need walls.model = \"dummy\"");
  // The packing sees no plate.
  EXPECT_HAS(error_of(minimal_plus("packing = 50\n" + plate + "x = 0.05\nthickness = 0.004\n")),
             "cases/bad.toml:9:1: key 'fill.packing' = 50: does not see baffles (tank.baffles)");
  // A mesh tank: its file, relative to the case's folder, and 3D only.
  EXPECT_HAS(error_of(minimal_plus(dummy + "[tank]\nshape = \"mesh\"\n")),
             "missing required key 'tank.mesh' (required when tank.shape = \"mesh\")");
  EXPECT_HAS(error_of(minimal_plus(dummy + "[tank]\nmesh = \"t.stl\"\n")),
             "key 'tank.mesh': is for tank.shape = \"mesh\"");
  EXPECT_HAS(error_of(minimal_plus(dummy + "[tank]\nshape = \"mesh\"\nmesh = \"no_such.stl\"\n")), "no such file");
  const std::string stl = (fs::path(SLOSHSPH_SOURCE_DIR) / "cases/test/chamfered_tank.stl").string();
  EXPECT_HAS(error_of(minimal_plus(dummy + "[tank]\nshape = \"mesh\"\nmesh = \"" + stl + "\"\n")),
             "key 'tank.shape' = \"mesh\": a mesh tank is 3D: needs dim = 3");
}

TEST(CaseFileErrors, SyntaxError) {
  const std::string m = error_of("dim = 2\nend_time = 0.5\n[fill\nheight = 0.03\n");
  EXPECT_HAS(m, "cases/bad.toml:3:");
  EXPECT_HAS(m, "TOML syntax error");
}

TEST(CaseFileErrors, FillAboveTank) {
  const std::string m = error_of(
      "dim = 2\nend_time = 0.5\n[tank]\nheight = 0.06\n[fill]\nheight = 0.07\n"
      "[resolution]\nN = 22\n");
  EXPECT_HAS(m, "cases/bad.toml:6:1: key 'fill.height' = 0.07: must be <= tank.height = 0.06");
}

TEST(CaseFileErrors, BlockMissingCoordinates) {
  std::string m = error_of(minimal_plus("block = true\nblock_max = [0.03, 0.06]\n"));
  EXPECT_HAS(m, "cases/bad.toml:7:1: missing required key 'fill.block_min' (required when fill.block = true)");

  m = error_of(minimal_plus("block = true\nblock_min = [0.0]\nblock_max = [0.03, 0.06]\n"));
  EXPECT_HAS(m, "cases/bad.toml:10:1: key 'fill.block_min': expected 2 numbers (x, z) for dim = 2, got 1");
}

TEST(CaseFileErrors, BlockOutsideTank) {
  std::string m = error_of(minimal_plus("block = true\nblock_min = [0.0, 0.0]\nblock_max = [0.2, 0.06]\n"));
  EXPECT_HAS(m, "cases/bad.toml:11:14: key 'fill.block_max[0]' = 0.2: must be <= 0.1");
  m = error_of(minimal_plus("block = true\nblock_min = [0.05, 0.0]\nblock_max = [0.02, 0.06]\n"));
  EXPECT_HAS(m, "key 'fill.block_max[0]' = 0.02: must be > fill.block_min[0] = 0.05");
}

// The packing closes the liquid by its flat surface at H: not with a block or a meniscus (a box's
// default); a negative count is refused as a value.
TEST(CaseFileErrors, PackingNeedsAFlatLayer) {
  std::string m = error_of(minimal_plus("packing = 10\n"));
  EXPECT_HAS(m, "key 'fill.packing' = 10: needs a layer with a flat surface (not fill.meniscus = true)");
  m =
      error_of(minimal_plus("packing = 10\nmeniscus = false\nblock = true\nblock_min = [0.0, 0.0]\n"
                            "block_max = [0.03, 0.03]\n"));
  EXPECT_HAS(m, "key 'fill.packing' = 10: needs a layer with a flat surface (not fill.block = true)");
  m = error_of(minimal_plus("packing = -1\n"));
  EXPECT_HAS(m, "cases/bad.toml:9:1: key 'fill.packing' = -1: must be >= 0");
}

// walls.periodic: axis names by dimension, a whole number of spacings per period, the liquid
// filling the period, and no gravity along a periodic z; [initial] flows and their needs.
TEST(CaseFile, PeriodicAxesAndInitialFlow) {
  const std::string box =
      "dim = 2\nend_time = 1.0\n[tank]\nlength = 1.0\nheight = 1.0\n[fill]\nheight = 1.0\n"
      "meniscus = false\n[resolution]\nN = 20\n[motion]\nlaw = \"rest\"\n[scheme]\ngravity = 0.0\n";
  Config c = parse_case(box + "[walls]\nperiodic = [\"z\", \"x\"]\n[initial]\nflow = \"shear\"\namplitude = 0.5\n",
                        "cases/p.toml");
  EXPECT_EQ(c.periodic, 3u);
  EXPECT_EQ(c.initial.flow, InitialFlow::Shear);
  EXPECT_EQ(c.initial.amplitude, 0.5);
  expect_same(parse_case(to_toml(c), "cases/p.toml"), c);
  c = parse_case(box + "[initial]\nflow = \"taylor_green\"\n", "cases/p.toml"); // free-slip box
  EXPECT_EQ(c.periodic, 0u);

  std::string m = error_of(box + "[walls]\nperiodic = [\"y\"]\n");
  EXPECT_HAS(m, "key 'walls.periodic[0]' = \"y\": must be one of x, z for dim = 2");
  m = error_of(box + "[walls]\nperiodic = [\"x\"]\n", {"resolution.N=30", "tank.length=0.99"});
  EXPECT_HAS(m, "is not a whole number of spacings");
  m = error_of(box + "[walls]\nperiodic = [\"z\"]\n", {"fill.height=0.5"});
  EXPECT_HAS(m, "the liquid must fill the whole period along z");
  m = error_of(box + "[walls]\nperiodic = [\"z\"]\n", {"scheme.gravity=9.81"});
  EXPECT_HAS(m, "a periodic z axis needs scheme.gravity = 0");
  m = error_of(box + "[walls]\nperiodic = \"x\"\n");
  EXPECT_HAS(m, "key 'walls.periodic'");
  m = error_of(box + "[initial]\nflow = \"shear\"\n");
  EXPECT_HAS(m, "key 'initial.flow' = \"shear\": needs walls.periodic");
  m = error_of(box + "[initial]\nflow = \"taylor_green\"\n", {"tank.length=0.5"});
  EXPECT_HAS(m, "needs a square box");
  m = error_of(box + "[initial]\nflow = \"vortex\"\n");
  EXPECT_HAS(m, "must be one of \"rest\", \"taylor_green\", \"shear\", \"standing_wave\"");
}

TEST(CaseFileErrors, ThreeDNeedsTankWidth) {
  const std::string m = error_of(
      "dim = 3\nend_time = 0.5\n[tank]\nlength = 0.1\n[fill]\nheight = 0.03\n"
      "[resolution]\nN = 22\n");
  EXPECT_HAS(m, "cases/bad.toml:3:1: missing required key 'tank.width' (required when dim = 3)");
}

TEST(CaseFileErrors, EndTimeAndEndPeriodsTogether) {
  const std::string m =
      error_of("dim = 2\nend_time = 0.5\nend_periods = 3\n[resolution]\nN = 22\n[fill]\nheight = 0.03\n");
  EXPECT_HAS(m, "cases/bad.toml:3:1: key 'end_periods'");
  EXPECT_HAS(m, "not both");
}

TEST(CaseFileErrors, TableLawNeedsAnExistingFile) {
  std::string m = error_of(minimal_plus("[motion]\nlaw = \"table\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:9:1: missing required key 'motion.file'");
  m = error_of(minimal_plus("[motion]\nlaw = \"table\"\nfile = \"no_such_law.csv\"\n"));
  EXPECT_HAS(m, "cases/bad.toml:11:1: key 'motion.file' = \"no_such_law.csv\": no such file");
}

// ---------------------------------------------------------------------------------------------
// The shipped cases.

std::vector<fs::path> case_files(const fs::path& under) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(under))
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CaseFile, EveryShippedCaseLoads) {
  const fs::path cases = fs::path(SLOSHSPH_SOURCE_DIR) / "cases";
  const auto files = case_files(cases);
  EXPECT_GE(files.size(), 21u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    try {
      const Config c = load_case(f.string());
      EXPECT_EQ(c.name, f.stem().string());
      expect_same(parse_case(to_toml(c), f.string()), c);
    } catch (const CaseError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(CaseFile, PaperCasesMatchTheirNames) {
  const fs::path paper = fs::path(SLOSHSPH_SOURCE_DIR) / "cases" / "paper";
  int count = 0;
  for (const char* fluid : {"oil", "water"})
    for (int dim : {2, 3})
      for (int N : {22, 33, 50, 75}) {
        const std::string stem = std::string(fluid) + "_" + std::to_string(dim) + "d_N" + std::to_string(N);
        SCOPED_TRACE(stem);
        const Config c = load_case((paper / (stem + ".toml")).string());
        ++count;
        EXPECT_EQ(c.dim, dim);
        EXPECT_EQ(c.N, N);
        EXPECT_EQ(c.fluid.preset, fluid);
        EXPECT_EQ(c.walls, std::string(fluid) == "water" ? WallType::FreeSlip : WallType::NoSlip);
        EXPECT_EQ(c.tank.length, 0.10);
        EXPECT_EQ(c.tank.height, 0.06);
        if (dim == 3) {
          EXPECT_EQ(c.tank.width, 0.06);
        }
        EXPECT_EQ(c.fill.height, 0.03);
        EXPECT_EQ(c.motion.law, MotionLawKind::Release);
        EXPECT_EQ(c.motion.envelope, EnvelopeKind::Exponential);
        EXPECT_EQ(c.motion.frequency, 6.51);
        EXPECT_EQ(c.motion.t_release, 0.077);
        EXPECT_EQ(c.motion.amplitude, 0.0595);
        EXPECT_EQ(c.motion.decay_time, 0.877);
        EXPECT_EQ(c.scheme.c0, 40.0);
        EXPECT_NEAR(c.end_time, 26.25 / 6.51, 1e-3);
        EXPECT_EQ(c.output.snapshot_interval, 0.0154);
        EXPECT_EQ(c.output.timeseries_interval, 0.0);
      }
  EXPECT_EQ(count, 16);
}

TEST(CaseFile, TestCasesHaveTheirSetups) {
  const fs::path dir = fs::path(SLOSHSPH_SOURCE_DIR) / "cases";
  const Config def = load_case((dir / "default_oil_2d.toml").string());
  EXPECT_EQ(def.dim, 2);
  EXPECT_EQ(def.N, 15);
  EXPECT_EQ(def.fluid.preset, "oil");
  EXPECT_NEAR(def.end_time, 3.0 / 6.51, 1e-3);

  const Config h2 = load_case((dir / "test" / "hydrostatic_2d.toml").string());
  EXPECT_EQ(h2.motion.law, MotionLawKind::Rest);
  EXPECT_EQ(h2.N, 12);
  EXPECT_FALSE(h2.fill.meniscus);
  EXPECT_EQ(h2.end_time, 0.3);

  const Config h3 = load_case((dir / "test" / "hydrostatic_3d.toml").string());
  EXPECT_EQ(h3.dim, 3);
  EXPECT_EQ(h3.N, 10);
  EXPECT_EQ(h3.tank.length, 0.03);
  EXPECT_EQ(h3.tank.width, 0.03);
  EXPECT_EQ(h3.end_time, 0.15);

  const Config acc = load_case((dir / "test" / "accelerated_2d.toml").string());
  EXPECT_EQ(acc.motion.law, MotionLawKind::Constant);
  EXPECT_EQ(acc.motion.acceleration, 9.81);

  const Config low = load_case((dir / "test" / "paper_2d_lowres.toml").string());
  EXPECT_EQ(low.N, 12);
  EXPECT_DOUBLE_EQ(low.end_time, 3.0 / 6.51);
}

} // namespace
} // namespace sloshsph

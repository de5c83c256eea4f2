// The command line end to end: a tiny run leaves its documented outputs; bad input is refused
// with exit code 1 and a message naming the file, line and key, before anything runs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
int run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(SLOSHSPH_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
} // namespace

TEST(Cli, RunWritesTheDocumentedOutputs) {
  const fs::path out = fs::temp_directory_path() / "sloshsph_cli_run";
  fs::remove_all(out);
  const std::string args = "run " + std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml --max-steps 20 " +
                           "--set output.snapshot_interval=0.001 --output " + out.string();
  ASSERT_EQ(run(args, out.string() + ".log"), 0) << slurp(out.string() + ".log");
  for (const char* f : {"timeseries.csv", "timeseries.columns.md", "summary.md", "case.toml", "derived.toml",
                        "snapshots/snapshots.xdmf", "snapshots/snap_000000.h5"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(slurp(out / "summary.md").find("status: completed"), std::string::npos);
  // The effective case reads back and runs.
  ASSERT_EQ(run("run " + (out / "case.toml").string() + " --max-steps 2 --output " + (out / "again").string(),
                out.string() + ".log2"),
            0)
      << slurp(out.string() + ".log2");
}

TEST(Cli, BadCaseIsRefusedBeforeRunning) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "dim = 2\nend_time = 0.1\n[fill]\nheight = 0.03\n[resolution]\nN = 12\n"
                                     "[scheme]\nc0 = -40.0\n";
  const fs::path log = dir / "log";
  EXPECT_EQ(run("run " + (dir / "bad.toml").string() + " --output " + (dir / "out").string(), log), 1);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find("bad.toml:8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scheme.c0"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused case must not create its output folder";
}

TEST(Cli, InfoDescribesTheCostAndTooBigIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_info";
  fs::create_directories(dir);
  const std::string paper = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/paper/oil_3d_N22.toml";
  ASSERT_EQ(run("info " + paper, dir / "info.log"), 0);
  const std::string msg = slurp(dir / "info.log");
  EXPECT_NE(msg.find("70894 fluid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("memory"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wall time"), std::string::npos) << msg;
  // N = 3000 in 3D needs terabytes: refused before anything is built or written.
  EXPECT_EQ(run("run " + paper + " --set resolution.N=3000 --output " + (dir / "out").string(), dir / "big.log"), 1);
  EXPECT_NE(slurp(dir / "big.log").find("--force"), std::string::npos) << slurp(dir / "big.log");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The command line end to end: a tiny run leaves its documented outputs; bad input is refused
// with exit code 1 and a message naming the file, line and key, before anything runs; the
// output folder (its lock, an earlier run's results), the threads and the progress lines.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "../support/read_text.hpp"
#include "../support/run_cli.hpp"
#include "scheme/isa.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace fs = std::filesystem;
using sloshsph::test_support::read_text;
constexpr auto run = sloshsph::test_support::run_cli;

namespace {} // namespace

TEST(Cli, RunWritesTheDocumentedOutputs) {
  const fs::path out = fs::temp_directory_path() / "sloshsph_cli_run";
  fs::remove_all(out);
  const std::string args = "run " + std::string(SLOSHSPH_SOURCE_DIR) +
                           "/cases/test/paper_2d_lowres.toml --max-steps 20 " +
                           "--set output.snapshot_interval=0.001 --output " + out.string();
  ASSERT_EQ(run(args, out.string() + ".log"), 0) << read_text(out.string() + ".log");
  for (const char* f : {"timeseries.csv", "timeseries.columns.md", "summary.md", "summary.json", "case.toml",
                        "derived.toml", "snapshots/snapshots.xdmf", "snapshots/snap_000000.h5"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string md = read_text(out / "summary.md");
  EXPECT_NE(md.find("status: completed"), std::string::npos);
  // summary.json holds every row of summary.md, with its label, its unit and the value unrounded.
  const auto j = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["quantities"]["steps"]["value"], 20);
  // The instruction set the pair kernels ran with, as the start-up chose it.
  EXPECT_EQ(j["instruction_set"], std::string(sloshsph::isa_name(sloshsph::active_isa())));
  EXPECT_NE(md.find(std::string("pair kernels for ") + std::string(sloshsph::isa_name(sloshsph::active_isa()))),
            std::string::npos);
  std::size_t rows = 0;
  for (const auto& [key, q] : j["quantities"].items()) {
    const std::string label = q["label"];
    EXPECT_NE(md.find("| " + label + " | "), std::string::npos) << key;
    ++rows;
  }
  EXPECT_EQ(rows, std::size_t(std::count(md.begin(), md.end(), '\n') - 6)) << md; // title, status, header lines
  EXPECT_NE(md.find(fmt::format("| E_D total | {:.6g} | J", double(j["quantities"]["E_D"]["value"]))),
            std::string::npos);
  // The effective case reads back and runs.
  ASSERT_EQ(run("run " + (out / "case.toml").string() + " --max-steps 2 --output " + (out / "again").string(),
                out.string() + ".log2"),
            0)
      << read_text(out.string() + ".log2");
}

// A packed fill (moving images in the disc) says so at the start, with what the packing did; a
// box's fill, which is not packed, says nothing of it.
TEST(Cli, APackedFillIsReported) {
  const fs::path out = fs::temp_directory_path() / "sloshsph_cli_packing";
  fs::remove_all(out);
  const std::string disc = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/cylinder_2d.toml";
  ASSERT_EQ(run("run " + disc + " --max-steps 1 --set walls.model='\"image\"' --output " + (out / "a").string(),
                out.string() + ".log"),
            0)
      << read_text(out.string() + ".log");
  const std::string log = read_text(out.string() + ".log");
  EXPECT_NE(log.find("fill: packed against the walls in 200 iterations"), std::string::npos) << log;
  EXPECT_NE(read_text(out / "a" / "case.toml").find("packing = 200"), std::string::npos);
  ASSERT_EQ(run("run " + disc + " --max-steps 1 --output " + (out / "b").string(), out.string() + ".log2"), 0);
  EXPECT_EQ(read_text(out.string() + ".log2").find("fill: packed"), std::string::npos);
  fs::remove_all(out);
}

TEST(Cli, BadCaseIsRefusedBeforeRunning) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "dim = 2\nend_time = 0.1\n[fill]\nheight = 0.03\n[resolution]\nN = 12\n"
                                     "[scheme]\nc0 = -40.0\n";
  const fs::path log = dir / "log";
  EXPECT_EQ(run("run " + (dir / "bad.toml").string() + " --output " + (dir / "out").string(), log), 1);
  const std::string msg = read_text(log);
  EXPECT_NE(msg.find("bad.toml:8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scheme.c0"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused case must not create its output folder";
}

TEST(Cli, InfoDescribesTheCostAndTooBigIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_info";
  fs::create_directories(dir);
  const std::string paper = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/paper/oil_3d_N22.toml";
  ASSERT_EQ(run("info " + paper, dir / "info.log"), 0);
  const std::string msg = read_text(dir / "info.log");
  EXPECT_NE(msg.find("70894 fluid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("memory"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wall time"), std::string::npos) << msg;
  // N = 3000 in 3D needs terabytes: refused before anything is built or written.
  EXPECT_EQ(run("run " + paper + " --set resolution.N=3000 --output " + (dir / "out").string(), dir / "big.log"), 1);
  EXPECT_NE(read_text(dir / "big.log").find("--force"), std::string::npos) << read_text(dir / "big.log");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

namespace {
// Every file under `dir` with its content, the lock file aside: what a refused run must leave as it was.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel != ".lock") out[rel] = e.is_regular_file() ? read_text(e.path()) : "<folder>";
  }
  return out;
}
const std::string lowres = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml";
} // namespace

// A folder that holds a run's results is refused unless --overwrite is given, and a refused run
// (whatever start-up check refuses it) leaves the folder byte for byte as it was; --overwrite
// removes the earlier results, and only them, before the new run writes.
TEST(Cli, ResultsAreNeverReplacedUnlessAsked) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_reuse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out", log = dir / "log";
  const std::string first = "run " + lowres +
                            " --max-steps 20 --set output.snapshot_interval=0.001 "
                            "--set output.checkpoint_interval=0.001 --output " +
                            out.string();
  ASSERT_EQ(run(first, log), 0) << read_text(log);
  ASSERT_TRUE(fs::exists(out / "snapshots/snap_000002.h5") && !fs::is_empty(out / "checkpoints"));
  std::ofstream(out / "notes.txt") << "a driver's file (run.log, validate.key): not a result\n";
  const auto before = contents(out);

  EXPECT_EQ(run("run " + lowres + " --max-steps 5 --set resolution.N=10 --output " + out.string(), log), 1);
  EXPECT_NE(read_text(log).find("--overwrite"), std::string::npos) << read_text(log);
  EXPECT_NE(read_text(log).find("timeseries.csv"), std::string::npos) << read_text(log);
  EXPECT_EQ(contents(out), before);
  // Start-up checks that fail after the folder check in the code, or before it, with --overwrite.
  EXPECT_EQ(run("run " + lowres + " --overwrite --set scheme.c0=-40 --output " + out.string(), log), 1)
      << read_text(log);
  EXPECT_EQ(contents(out), before);
  const std::string paper = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/paper/oil_3d_N22.toml";
  EXPECT_EQ(run("run " + paper + " --overwrite --set resolution.N=3000 --output " + out.string(), log), 1)
      << read_text(log);
  EXPECT_EQ(contents(out), before);

  // --overwrite: the folder then holds what a fresh run writes, and the driver's file.
  const std::string second = " --max-steps 5 --set resolution.N=10 --set output.snapshot_interval=0.001 --output ";
  ASSERT_EQ(run("run " + lowres + " --overwrite" + second + out.string(), log), 0) << read_text(log);
  ASSERT_EQ(run("run " + lowres + second + (dir / "fresh").string(), log), 0) << read_text(log);
  auto now = contents(out), fresh = contents(dir / "fresh");
  EXPECT_EQ(now.erase("notes.txt"), 1u);
  std::set<std::string> now_names, fresh_names;
  for (const auto& kv : now) now_names.insert(kv.first);
  for (const auto& kv : fresh) fresh_names.insert(kv.first);
  EXPECT_EQ(now_names, fresh_names);
  EXPECT_NE(read_text(out / "case.toml").find("N = 10"), std::string::npos);

  // The case: a start-up failure (`checkpoints` is a file) truncated timeseries.csv.
  const fs::path odd = dir / "odd";
  fs::create_directories(odd);
  std::ofstream(odd / "timeseries.csv") << "time,step\n0,0\n";
  std::ofstream(odd / "checkpoints") << "not a folder\n";
  EXPECT_EQ(run("run " + lowres + " --max-steps 5 --output " + odd.string(), log), 1);
  EXPECT_EQ(read_text(odd / "timeseries.csv"), "time,step\n0,0\n");
  // `--output ""` is refused, not taken for the case's folder.
  EXPECT_EQ(run("run " + lowres + " --max-steps 5 --output \"\"", log), 1);
  EXPECT_NE(read_text(log).find("--output"), std::string::npos) << read_text(log);
}

// A run holds an exclusive lock on its folder: while another process holds it (here the test,
// with flock, writing what a run writes), `run` and `restart` are refused naming the holder, and
// nothing is written; once it is released the run goes, and records itself in the lock file.
TEST(Cli, ALockedFolderIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_lock";
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  const fs::path out = dir / "out", log = dir / "log";
  const int fd = ::open((out / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string holder = "pid 4242 on host elsewhere\n";
  ASSERT_EQ(::write(fd, holder.data(), holder.size()), ssize_t(holder.size()));
  EXPECT_EQ(run("run " + lowres + " --max-steps 5 --overwrite --output " + out.string(), log), 1);
  EXPECT_NE(read_text(log).find("in use by another run (pid 4242 on host elsewhere"), std::string::npos)
      << read_text(log);
  EXPECT_EQ(run("restart " + out.string(), log), 1);
  EXPECT_NE(read_text(log).find("pid 4242"), std::string::npos) << read_text(log);
  EXPECT_TRUE(contents(out).empty());
  EXPECT_EQ(read_text(out / ".lock"), holder);
  ::close(fd);
  ASSERT_EQ(run("run " + lowres + " --max-steps 5 --output " + out.string(), log), 0) << read_text(log);
  const std::string mine = read_text(out / ".lock");
  EXPECT_EQ(mine.rfind("pid ", 0), 0u) << mine;
  EXPECT_EQ(mine.find("4242"), std::string::npos) << mine;
}

// --threads and the case file's threads: negative is refused, not taken for "all cores".
TEST(Cli, NegativeThreadsAreRefused) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_threads";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log";
  EXPECT_EQ(run("run " + lowres + " --max-steps 5 --threads -3 --output " + (dir / "a").string(), log), 1);
  EXPECT_NE(read_text(log).find("--threads -3"), std::string::npos) << read_text(log);
  std::ofstream(dir / "neg.toml") << "dim = 2\nthreads = -1\nend_time = 0.1\n[fill]\nheight = 0.03\n"
                                     "[resolution]\nN = 12\n";
  EXPECT_EQ(run("run " + (dir / "neg.toml").string() + " --output " + (dir / "b").string(), log), 1);
  EXPECT_NE(read_text(log).find("neg.toml:2"), std::string::npos) << read_text(log);
  EXPECT_NE(read_text(log).find("threads"), std::string::npos) << read_text(log);
  EXPECT_FALSE(fs::exists(dir / "a") || fs::exists(dir / "b"));
}

// OpenMP waits passively unless the user chose a policy; libgomp's own report (OMP_DISPLAY_ENV)
// says which it took: GOMP_SPINCOUNT 0 is the passive policy (300000 the default, 3e10 active).
TEST(Cli, PassiveWaitPolicyUnlessTheUserSetsOne) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_wait";
  fs::create_directories(dir);
  auto last_spincount = [&](const std::string& env) {
    const fs::path log = dir / "log";
    const std::string cmd = "env -u OMP_WAIT_POLICY " + env + " OMP_DISPLAY_ENV=verbose " + SLOSHSPH_BINARY + " info " +
                            lowres + " > " + log.string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    const std::string text = read_text(log), key = "GOMP_SPINCOUNT = '";
    const auto at = text.rfind(key);
    if (at == std::string::npos) return std::string("none");
    const auto from = at + key.size();
    return text.substr(from, text.find('\'', from) - from);
  };
  EXPECT_EQ(last_spincount(""), "0");
  EXPECT_EQ(last_spincount("OMP_WAIT_POLICY=active"), "30000000000");
}

// Into a file (a log), the progress is whole lines, the last state included when the run stops
// early; a warning is a line of its own. On a terminal (a pseudo-terminal from `script`) it is
// rewritten in place.
TEST(Cli, ProgressIntoAFileIsWholeLines) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_progress";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log";
  // c0 = 3 m/s violates eq. (4): a warning.
  const std::string args =
      "run " + lowres + " --max-steps 30 --set scheme.c0=3 --set output.progress_interval=0.001 --output ";
  ASSERT_EQ(run(args + (dir / "a").string(), log), 0) << read_text(log);
  const std::string text = read_text(log);
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  std::istringstream lines(text);
  bool warned = false, last = false;
  for (std::string l; std::getline(lines, l);) {
    if (l.find("warning:") != std::string::npos) warned = l.rfind("warning:", 0) == 0;
    if (l.find(" step ") != std::string::npos && l.find("ETA") != std::string::npos) {
      EXPECT_EQ(l.rfind("t = ", 0), 0u) << l;
      last = l.find(" step 30 ") != std::string::npos;
    }
  }
  EXPECT_TRUE(warned) << text;
  EXPECT_TRUE(last) << "the last line is the last step's\n" << text;
  if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "no /usr/bin/script for a pseudo-terminal";
  const std::string tty = "/usr/bin/script -qec '" + std::string(SLOSHSPH_BINARY) + " " + args + (dir / "b").string() +
                          "' /dev/null > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(tty.c_str()), 0) << read_text(log);
  EXPECT_NE(read_text(log).find("\rt = "), std::string::npos) << read_text(log);
}

// Command-line mistakes are bad input (exit 1) with a message naming them (issue 56, item 11);
// --version names the commit the binary is built from.
TEST(Cli, CommandLineMistakesAreNamed) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_mistakes";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cs = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml";
  EXPECT_EQ(run("fo " + cs, dir / "sub.log"), 1);
  EXPECT_NE(read_text(dir / "sub.log").find("unknown subcommand 'fo' (the subcommands are run, restart, info, bench"),
            std::string::npos)
      << read_text(dir / "sub.log");
  EXPECT_EQ(run("--version", dir / "version.log"), 0);
  EXPECT_EQ(read_text(dir / "version.log").rfind("sloshsph 0.1.0 (commit ", 0), 0u) << read_text(dir / "version.log");
  EXPECT_EQ(run("run " + cs + " --max-steps -5 -o " + (dir / "out").string(), dir / "steps.log"), 1);
  EXPECT_NE(read_text(dir / "steps.log").find("--max-steps: must be >= 0"), std::string::npos)
      << read_text(dir / "steps.log");
  EXPECT_EQ(run("run " + cs + " --rebalance-above 0.5 -o " + (dir / "out").string(), dir / "rebalance.log"), 1);
  EXPECT_NE(read_text(dir / "rebalance.log").find("--rebalance-above"), std::string::npos)
      << read_text(dir / "rebalance.log");
  EXPECT_EQ(run("run " + cs + " --bogus", dir / "option.log"), 1);
  EXPECT_NE(read_text(dir / "option.log").find("--bogus"), std::string::npos) << read_text(dir / "option.log");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// `restart --set end_time=` (or end_periods=) extends a finished run from its last checkpoint,
// which a run writes where it ends; any other key, an end not after the checkpoint, or a
// restart of a complete run without a new end is refused with exit 1 and the folder untouched.
TEST(Cli, RestartExtendsAFinishedRun) {
  const fs::path dir = fs::temp_directory_path() / "sloshsph_cli_extend";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cs = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml";
  const fs::path out = dir / "run";
  ASSERT_EQ(run("run " + cs + " --threads 1 --set end_time=0.03 --set output.snapshot_interval=0 -o " + out.string(),
                dir / "run.log"),
            0)
      << read_text(dir / "run.log");
  const std::string series = read_text(out / "timeseries.csv"), summary = read_text(out / "summary.md");
  for (const std::string& bad :
       {std::string(""), std::string(" --set scheme.c0=30"), std::string(" --set end_time=0.02")}) {
    EXPECT_EQ(run("restart " + out.string() + bad, dir / "bad.log"), 1) << bad;
    EXPECT_EQ(read_text(out / "timeseries.csv"), series) << bad;
    EXPECT_EQ(read_text(out / "summary.md"), summary) << bad;
  }
  EXPECT_NE(read_text(dir / "bad.log").find("is not after the checkpoint's t = 0.03 s"), std::string::npos)
      << read_text(dir / "bad.log");
  EXPECT_EQ(run("restart " + out.string() + " --set scheme.c0=30", dir / "bad.log"), 1);
  EXPECT_NE(read_text(dir / "bad.log").find("may change end_time or end_periods only"), std::string::npos);
  EXPECT_EQ(run("restart " + out.string(), dir / "bad.log"), 1);
  EXPECT_NE(read_text(dir / "bad.log").find("is complete (t = 0.03 s = end_time)"), std::string::npos);

  ASSERT_EQ(run("restart " + out.string() + " --threads 1 --set end_time=0.05", dir / "extend.log"), 0)
      << read_text(dir / "extend.log");
  EXPECT_NE(read_text(dir / "extend.log").find("extending the run: end_time 0.03 s -> 0.05 s"), std::string::npos);
  EXPECT_NE(read_text(out / "case.toml").find("end_time = 0.05 "), std::string::npos);
  EXPECT_NE(read_text(out / "summary.md").find("| simulated time | 0.05 | s |"), std::string::npos);
  // The rows before the old end are kept as they were; the steps go on from there, each once.
  const std::string extended = read_text(out / "timeseries.csv");
  const std::size_t last_row = series.rfind('\n', series.size() - 2) + 1;
  EXPECT_EQ(extended.compare(0, last_row, series, 0, last_row), 0);
  std::istringstream rows(extended);
  std::string line;
  long previous = -1, n = 0;
  while (std::getline(rows, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    const long step = std::stol(line.substr(line.find(',') + 1));
    EXPECT_EQ(step, previous + 1) << line.substr(0, 40);
    previous = step;
    ++n;
  }
  EXPECT_GT(n, 0);
}

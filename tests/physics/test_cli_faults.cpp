// Faults around a run (issue 56, items 3, 4 and 10): a disk that fills up during the run, a
// resolution far beyond the machine, and a case whose predicted cost is absurd. The full-disk
// tests mount a small tmpfs (they need root and a mount namespace that allows it; otherwise they
// are skipped, saying so).
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/read_text.hpp"
#include "../support/run_cli.hpp"
#include "io/checkpoint.hpp"
#include "io/timeseries.hpp"

namespace fs = std::filesystem;
using sloshsph::test_support::read_text;
constexpr auto run = sloshsph::test_support::run_cli;

namespace {

const std::string kCase = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/paper_2d_lowres.toml";

// Exit status -1: a signal ended it (the segfault of item 3).
const auto& sh = sloshsph::test_support::run_shell;
// The same under a 1 GB address-space limit: a command that allocates the particles of a huge
// case fails (std::bad_alloc, exit 2) instead of answering from the case alone.
int run_small(const std::string& args, const fs::path& log) {
  return sh("ulimit -v 1000000; exec " + std::string(SLOSHSPH_BINARY) + " " + args, log);
}

// A tmpfs of `size` at `dir` for the life of the object; mounted() false where not permitted.
class Tmpfs {
 public:
  Tmpfs(fs::path dir, const std::string& size) : dir_(std::move(dir)) {
    fs::create_directories(dir_);
    ok_ = ::geteuid() == 0 && ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~Tmpfs() {
    if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  bool mounted() const { return ok_; }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  bool ok_ = false;
};

// Every line of a time series after its header and comments has the header's number of fields,
// and the file ends with a line break.
void expect_whole_rows(const fs::path& csv) {
  const std::string text = read_text(csv);
  ASSERT_FALSE(text.empty()) << csv;
  EXPECT_EQ(text.back(), '\n') << csv << " ends inside a row: ..."
                               << text.substr(text.size() - std::min<size_t>(80, text.size()));
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const long n = fields(line);
  long rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++rows;
    EXPECT_EQ(fields(line), n) << csv << " row " << rows << ": " << line.substr(0, 80);
  }
  EXPECT_GT(rows, 0) << csv;
}

} // namespace

// Item 3: the disk fills during the run. Before: exit 139 (a segfault in H5F__close_cb at exit,
// after a failed H5Fclose), a checkpoint_*.h5.tmp left behind, or the time series cut mid-row.
// Now: exit 2, the file and "No space left on device" named, whole rows, no temporary file,
// and the newest checkpoint restarts. Two fills: a snapshot fails first, or a checkpoint does.
TEST(CliFaults, AFullDiskEndsWithAMessageWholeRowsAndAUsableCheckpoint) {
  struct Fill {
    const char* size;
    const char* sets;
  };
  for (const Fill f : {Fill{"2100k", "--set output.snapshot_interval=0.005 --set output.checkpoint_interval=0.005"},
                       Fill{"2300k", "--set output.checkpoint_interval=0.02"}}) {
    SCOPED_TRACE(std::string("tmpfs of ") + f.size + ", " + f.sets);
    const fs::path base = fs::temp_directory_path() / ("sloshsph_full_" + std::to_string(::getpid()));
    Tmpfs disk(base / "disk", f.size);
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root and mount permission): not tested";
    const fs::path out = disk.dir() / "r", log = base / "log";
    const int rc = run("run " + kCase + " " + f.sets + " --output " + out.string(), log);
    const std::string msg = read_text(log);
    EXPECT_EQ(rc, 2) << msg;
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
    EXPECT_TRUE(std::regex_search(msg, std::regex("error: .*'" + out.string() + "/[^']+': No space left on device")) ||
                msg.find("time series '" + (out / "timeseries.csv").string() + "'") != std::string::npos)
        << "the message names the file: " << msg;
    expect_whole_rows(out / "timeseries.csv");
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_NE(e.path().extension(), ".tmp") << "left behind: " << e.path();
    // The newest checkpoint reads and a restart (on a disk with room) continues from it.
    const std::vector<std::string> ckpts = sloshsph::CheckpointStore((out / "checkpoints").string()).files();
    ASSERT_FALSE(ckpts.empty()) << msg;
    const sloshsph::CheckpointData d = sloshsph::read_checkpoint(ckpts.front());
    const fs::path copy = base / "copy";
    fs::remove_all(copy);
    fs::copy(out, copy, fs::copy_options::recursive);
    const long step = long(d.scalar("step"));
    const int rc2 = run("restart " + copy.string() + " --max-steps " + std::to_string(step + 5), base / "log2");
    const std::string msg2 = read_text(base / "log2");
    EXPECT_EQ(rc2, 0) << msg2;
    EXPECT_NE(msg2.find("restarting from " + (copy / "checkpoints" / fs::path(ckpts.front()).filename()).string()),
              std::string::npos)
        << msg2;
    expect_whole_rows(copy / "timeseries.csv");
    fs::remove_all(copy);
  }
}

// Item 3, the time series alone: rows until the disk is full. Before, the stream's buffer went
// out in pieces and the file ended inside a row; now it ends on the last whole row, the error
// names the file, and later rows are refused.
TEST(CliFaults, ATimeSeriesOnAFullDiskEndsOnAWholeRow) {
  Tmpfs disk(fs::temp_directory_path() / ("sloshsph_full_ts_" + std::to_string(::getpid())), "64k");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root and mount permission): not tested";
  const fs::path csv = disk.dir() / "ts.csv";
  std::string error;
  {
    sloshsph::TimeSeriesWriter w(csv.string(), {{"time", "s", "t"}, {"a", "m", "a"}, {"b", "m", "b"}});
    try {
      for (int i = 0; i < 100000; ++i) {
        w.write_row({i * 1e-3, 1.0 / (i + 3), -2.0 / (i + 7)});
        if (i % 50 == 0) w.flush();
      }
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    EXPECT_THROW(w.write_row({0, 0, 0}), std::runtime_error);
  } // the destructor reports nothing more and does not throw
  EXPECT_NE(error.find(csv.string()), std::string::npos) << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  expect_whole_rows(csv);
}

// Item 4: `info` at a resolution far beyond the machine answers from the case alone (it printed
// 0 ghosts, dt 0 and 0 steps at N = 200000, and at N = 3000 built the particles for minutes:
// under a 1 GB limit that fails); `run` is refused by the memory check with exit 1, nothing
// created, before anything is allocated.
TEST(CliFaults, AHugeResolutionIsEstimatedFromTheCaseAndRefused) {
  const fs::path dir = fs::temp_directory_path() / ("sloshsph_huge_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string case3d = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/paper/oil_3d_N22.toml";
  for (const std::string& args : {kCase + " --set resolution.N=200000", case3d + " --set resolution.N=3000",
                                  case3d + " --set resolution.N=200000"}) {
    SCOPED_TRACE(args);
    ASSERT_EQ(run_small("info " + args, dir / "log"), 0) << read_text(dir / "log");
    const std::string msg = read_text(dir / "log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(msg, m, std::regex("particles: ([0-9]+) fluid, ([0-9]+) wall ghosts"))) << msg;
    EXPECT_GT(std::stod(m[1]), 1e8) << msg;
    EXPECT_GT(std::stod(m[2]), 0) << msg;
    ASSERT_TRUE(std::regex_search(msg, m, std::regex("dt at t = 0: ([0-9.e+-]+) s"))) << msg;
    EXPECT_GT(std::stod(m[1]), 0) << msg;
    ASSERT_TRUE(std::regex_search(msg, m, std::regex("at least ([0-9]+) \\("))) << msg;
    EXPECT_GT(std::stod(m[1]), 1e5) << msg;
  }
  EXPECT_EQ(run_small("run " + kCase + " --set resolution.N=200000 --output " + (dir / "out").string(), dir / "log"), 1)
      << read_text(dir / "log");
  EXPECT_NE(read_text(dir / "log").find("error: the case needs about"), std::string::npos) << read_text(dir / "log");
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// Item 10: dt_max = 1e-30 (4.6e29 steps) and a 1 km release amplitude (the liquid at rest
// compressed by 3000%) ran with only a warning. Now `run` refuses them with the numbers, exit 1,
// nothing created, unless --force; `info` says so. The paper's largest case is not refused.
TEST(CliFaults, AnAbsurdCostIsRefusedUnlessForced) {
  const fs::path dir = fs::temp_directory_path() / ("sloshsph_absurd_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out", log = dir / "log";
  struct Absurd {
    const char* set;
    const char* says;
  };
  for (const Absurd a : {Absurd{"scheme.dt_max=1e-30", "the run needs at least 4.61e+29 steps"},
                         Absurd{"motion.amplitude=1000", "compresses the liquid at rest by 3.14e+03%"}}) {
    SCOPED_TRACE(a.set);
    // --max-steps: were it not refused, the test would stop after 1000 steps rather than hang.
    EXPECT_EQ(run("run " + kCase + " --set " + a.set + " --max-steps 1000 --output " + out.string(), log), 1)
        << read_text(log);
    EXPECT_NE(read_text(log).find(a.says), std::string::npos) << read_text(log);
    EXPECT_NE(read_text(log).find("pass --force"), std::string::npos) << read_text(log);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(run("info " + kCase + " --set " + a.set, log), 0) << read_text(log);
    EXPECT_TRUE(std::regex_search(
        read_text(log),
        std::regex("warning: [^\n]*" + std::regex_replace(std::string(a.says), std::regex("[.+]"), "\\$&") +
                   "[^\n]*`run` refuses it unless --force")))
        << read_text(log);
    EXPECT_EQ(run("run " + kCase + " --set " + a.set + " --force --max-steps 2 --output " + out.string(), log), 0)
        << read_text(log);
    fs::remove_all(out);
  }
  for (const char* c : {"/cases/paper/oil_3d_N75.toml", "/cases/paper/water_2d_N75.toml"}) {
    EXPECT_EQ(run("info " + std::string(SLOSHSPH_SOURCE_DIR) + c + " --threads 1", log), 0) << read_text(log);
    EXPECT_EQ(read_text(log).find("warning:"), std::string::npos) << read_text(log);
  }
  fs::remove_all(dir);
}

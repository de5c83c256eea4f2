// The output folder's lock and its results (io/run_folder).
#include "io/run_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "../support/read_text.hpp"

namespace fs = std::filesystem;
using sloshsph::test_support::read_text;
using namespace sloshsph;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sloshsph_run_folder_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}
} // namespace

// Until claim(), nothing is created: no folder, no lock file.
TEST(RunFolder, NothingIsWrittenBeforeTheClaim) {
  const fs::path d = fresh_dir("claim");
  {
    RunFolder f(d.string());
    EXPECT_TRUE(f.present({"timeseries.csv"}).empty());
    EXPECT_FALSE(fs::exists(d));
    f.claim();
    EXPECT_TRUE(fs::exists(d / ".lock"));
    EXPECT_EQ(read_text(d / ".lock").rfind("pid " + std::to_string(::getpid()) + " on host ", 0), 0u)
        << read_text(d / ".lock");
  }
  fs::create_directories(d / "other");
  RunFolder f((d / "other").string());
  EXPECT_FALSE(fs::exists(d / "other" / ".lock"));
  fs::remove_all(d);
}

// A second holder, even in the same process (flock locks belong to the open file), is refused
// with the first one's pid and host; after the first is gone, it gets the folder.
TEST(RunFolder, ASecondRunIsRefusedNamingTheHolder) {
  const fs::path d = fresh_dir("second");
  std::optional<RunFolder> first(std::in_place, d.string());
  first->claim();
  try {
    RunFolder second(d.string());
    FAIL() << "no refusal";
  } catch (const FolderError& e) {
    const std::string msg = e.what();
    const std::string holder = "in use by another run (pid " + std::to_string(::getpid()) + " on host ";
    EXPECT_NE(msg.find(holder), std::string::npos) << msg;
    EXPECT_NE(msg.find(d.string()), std::string::npos) << msg;
  }
  first.reset();
  RunFolder again(d.string());
  EXPECT_NO_THROW(again.claim());
  fs::remove_all(d);
}

// remove() takes the named entries, files or folders, and nothing else; a file is not a folder.
TEST(RunFolder, RemoveTakesOnlyTheNamedEntries) {
  const fs::path d = fresh_dir("remove");
  fs::create_directories(d / "snapshots");
  std::ofstream(d / "snapshots" / "snap_000000.h5") << "x";
  std::ofstream(d / "timeseries.csv") << "x";
  std::ofstream(d / "run.log") << "x";
  RunFolder f(d.string());
  EXPECT_EQ(f.present({"timeseries.csv", "summary.md", "snapshots"}),
            (std::vector<std::string>{"timeseries.csv", "snapshots"}));
  f.claim();
  f.remove({"timeseries.csv", "summary.md", "snapshots"});
  EXPECT_FALSE(fs::exists(d / "timeseries.csv") || fs::exists(d / "snapshots"));
  EXPECT_TRUE(fs::exists(d / "run.log") && fs::exists(d / ".lock"));
  EXPECT_THROW(RunFolder((d / "run.log").string()), FolderError);
  fs::remove_all(d);
}

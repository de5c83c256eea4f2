// The command line against bad input (issue 56, items 7, 9, 10): strings that must survive
// case.toml and the checkpoints, motion tables that are broken or end too early, and case or
// table files that are not regular files. Bad input exits 1 and writes nothing, for every command.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/read_text.hpp"
#include "../support/run_cli.hpp"
#include "io/checkpoint.hpp"

namespace fs = std::filesystem;
using sloshsph::test_support::read_text;
constexpr auto run = sloshsph::test_support::run_cli;

namespace {

// A fresh folder for the test under the system's temporary directory.
fs::path fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / (std::string("sloshsph_cli_input_") + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A tiny 2D case (216 particles) moved by the table `law.csv` next to it, for 0.02 s.
constexpr const char* kTableCase =
    "dim = 2\nend_time = 0.02\n[tank]\nlength = 0.1\nheight = 0.06\n"
    "[fill]\nheight = 0.03\n[resolution]\nN = 8\n"
    "[motion]\nlaw = \"table\"\nfile = \"law.csv\"\n";

#define EXPECT_HAS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text) << "\nexpected: " << (part)
} // namespace

// Item 7: a name with a newline went raw into a comment line of case.toml and of the
// checkpoints' case text, which then did not parse: `restart` failed.
TEST(CliInput, ANameWithANewlineSurvivesCaseTomlAndRestart) {
  const fs::path dir = fresh_dir();
  std::ofstream(dir / "nl.toml") << "name = \"two\\nlines \\\"quoted\\\" \\\\ \\u00e9\"\n"
                                 << "dim = 2\nend_time = 0.02\n[fill]\nheight = 0.03\n[resolution]\nN = 8\n"
                                 << "[motion]\nlaw = \"rest\"\n[output]\ncheckpoint_interval = 0.0001\n";
  const fs::path out = dir / "out";
  ASSERT_EQ(run("run " + (dir / "nl.toml").string() + " --max-steps 3 -o " + out.string(), dir / "run.log"), 0)
      << read_text(dir / "run.log");
  EXPECT_HAS(read_text(out / "case.toml"), "name = \"two\\nlines \\\"quoted\\\" \\\\ \u00e9\"");
  // The written case reads back and runs; restart reads the checkpoint's copy of it.
  EXPECT_EQ(run("info " + (out / "case.toml").string(), dir / "info.log"), 0) << read_text(dir / "info.log");
  EXPECT_EQ(run("restart " + out.string() + " --max-steps 6", dir / "restart.log"), 0)
      << read_text(dir / "restart.log");
}

// --output and restart's folder were pasted between quotes into a TOML override: a backslash
// was read as an escape ("D\b" became D and a backspace) and a quote made the text a plain string.
TEST(CliInput, TheOutputFolderIsTakenAsGiven) {
  const fs::path dir = fresh_dir();
  const std::string name = "D\\b\"q"; // D\b"q
  ASSERT_EQ(run("run " + std::string(SLOSHSPH_SOURCE_DIR) +
                    "/cases/test/paper_2d_lowres.toml --max-steps 2 "
                    "--set resolution.N=8 --set output.checkpoint_interval=0.0001 -o '" +
                    (dir / name).string() + "'",
                dir / "run.log"),
            0)
      << read_text(dir / "run.log");
  ASSERT_TRUE(fs::is_directory(dir / name)) << read_text(dir / "run.log");
  EXPECT_TRUE(fs::exists(dir / name / "case.toml"));
  EXPECT_EQ(run("restart '" + (dir / name).string() + "' --max-steps 4", dir / "restart.log"), 0)
      << read_text(dir / "restart.log");
  EXPECT_HAS(read_text(dir / "restart.log"), "results in " + (dir / name).string());
}

// Item 9: a table that ends before end_time held the tank still from there (v jumped from 0.114
// m/s to 0) and the run exited 0. Refused by run and info, unless motion.after_table = "hold".
TEST(CliInput, ATableShorterThanTheRunIsRefused) {
  const fs::path dir = fresh_dir();
  std::ofstream(dir / "case.toml") << kTableCase;
  std::ofstream(dir / "law.csv") << "t,z\n0,0\n0.004,0.0001\n0.008,0.0002\n0.01,0.0004\n";
  const std::string expected = "error: motion table '" + (dir / "law.csv").string() +
                               "' ends at t = 0.01 s, before end_time = 0.02 s: from there the tank would be held "
                               "at rest (v jumps from 0.114 m/s to 0)";
  for (const std::string& command : {"run -o " + (dir / "out").string(), std::string("info")}) {
    EXPECT_EQ(run(command + " " + (dir / "case.toml").string(), dir / "log"), 1) << command;
    EXPECT_HAS(read_text(dir / "log"), expected);
    EXPECT_HAS(read_text(dir / "log"), "motion.after_table = \"hold\"");
    EXPECT_FALSE(fs::exists(dir / "out")) << command;
  }
  // Asked for, the hold runs, and the log says it.
  ASSERT_EQ(run("run " + (dir / "case.toml").string() + " --set motion.after_table=hold --max-steps 2 -o " +
                    (dir / "out").string(),
                dir / "hold.log"),
            0)
      << read_text(dir / "hold.log");
  EXPECT_HAS(read_text(dir / "hold.log"), "after t = 0.01 s held at rest");
}

// A checkpoint written before motion.after_table existed (its case text has no such key) held a
// short table: restart continues it as it began rather than refusing a run it cannot be told about.
TEST(CliInput, ACheckpointOfAnOlderVersionKeepsItsHold) {
  const fs::path dir = fresh_dir();
  std::ofstream(dir / "case.toml") << kTableCase;
  std::ofstream(dir / "law.csv") << "t,z\n0,0\n0.004,0.0001\n0.008,0.0002\n0.01,0.0004\n";
  const fs::path out = dir / "out";
  ASSERT_EQ(run("run " + (dir / "case.toml").string() +
                    " --set motion.after_table=hold --max-steps 3 "
                    "--set output.checkpoint_interval=0.0001 -o " +
                    out.string(),
                dir / "run.log"),
            0)
      << read_text(dir / "run.log");
  // The newest checkpoint again, its case text as an older version wrote it.
  sloshsph::CheckpointStore store((out / "checkpoints").string());
  sloshsph::CheckpointData d;
  std::vector<std::string> warnings;
  ASSERT_FALSE(store.latest_valid(d, warnings).empty());
  const auto at = d.text.find("\nafter_table = ");
  ASSERT_NE(at, std::string::npos);
  d.text.erase(at, d.text.find('\n', at + 1) - at);
  store.write(d);
  EXPECT_EQ(run("restart " + out.string() + " --max-steps 5", dir / "restart.log"), 0)
      << read_text(dir / "restart.log");
  EXPECT_HAS(read_text(dir / "restart.log"), "held at rest");
}

// Item 9: a broken table was found only when the run built it (exit 2, the code of a failure
// while running) and `info` exited 0; a NUL byte in it cut the message there.
TEST(CliInput, ABrokenTableIsBadInputForEveryCommand) {
  const fs::path dir = fresh_dir();
  std::ofstream(dir / "case.toml") << kTableCase;
  std::ofstream(dir / "law.csv") << std::string("t,z\n0,0\n0.01,0\n0.0\0tail,0\n0.03,0\n", 33);
  const std::string expected = "error: motion table '" + (dir / "law.csv").string() +
                               "', line 4: time cell '0.0\\x00tail' is not a finite number\n";
  for (const std::string& command : {"run -o " + (dir / "out").string(), std::string("info"), std::string("bench")}) {
    EXPECT_EQ(run(command + " " + (dir / "case.toml").string(), dir / "log"), 1) << command;
    EXPECT_HAS(read_text(dir / "log"), expected);
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Item 10: `info /dev/zero` read for ever (and a FIFO without a writer blocks in open()); a
// motion table given as either is refused as well.
TEST(CliInput, ACaseOrTableThatIsNotARegularFileIsRefused) {
  const fs::path dir = fresh_dir();
  ASSERT_EQ(::mkfifo((dir / "fifo.toml").c_str(), 0600), 0);
  for (const std::string& case_file : {std::string("/dev/zero"), (dir / "fifo.toml").string()}) {
    EXPECT_EQ(run("info " + case_file, dir / "log"), 1) << case_file;
    EXPECT_HAS(read_text(dir / "log"),
               "error: " + case_file + ": is not a regular file (a device, a FIFO or a socket)");
  }
  std::ofstream(dir / "case.toml") << kTableCase;
  EXPECT_EQ(run("run " + (dir / "case.toml").string() + " --set motion.file=/dev/zero -o " + (dir / "out").string(),
                dir / "log"),
            1);
  EXPECT_HAS(read_text(dir / "log"), "key 'motion.file' = \"/dev/zero\": '/dev/zero' is not a regular file");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// SLOSHSPH_ISA names an instruction set the binary and the CPU can run, or the run is refused
// with the choices, before anything is written.
TEST(CliInput, AnUnknownInstructionSetIsRefused) {
  const fs::path dir = fresh_dir();
  const fs::path log = dir / "log.txt";
  const std::string c = std::string(SLOSHSPH_SOURCE_DIR) + "/cases/test/hydrostatic_2d.toml";
  EXPECT_EQ(sloshsph::test_support::run_shell("SLOSHSPH_ISA=avx9000 " + std::string(SLOSHSPH_BINARY) + " run " + c +
                                                  " --max-steps 1 --output " + (dir / "out").string(),
                                              log),
            1);
  const std::string text = read_text(log);
  EXPECT_NE(text.find("SLOSHSPH_ISA = 'avx9000'"), std::string::npos) << text;
  EXPECT_NE(text.find("'x86-64-v2'"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(sloshsph::test_support::run_shell("SLOSHSPH_ISA=x86-64-v2 " + std::string(SLOSHSPH_BINARY) + " run " + c +
                                                  " --max-steps 1 --output " + (dir / "out").string(),
                                              log),
            0)
      << read_text(log);
}

// Checkpoint files: round trip, atomic rotation of the last two, and refusal of truncated or
// corrupted files with the file named, falling back to the previous checkpoint.
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace sloshsph;
namespace fs = std::filesystem;

namespace {
CheckpointData sample(double t) {
  CheckpointData d;
  d.reals["r"] = {1.0, 2.5, -3.0, t};
  d.ints["id"] = {7, 8, 9};
  d.scalars["t"] = t;
  d.text = "name = \"x\"\n";
  return d;
}
fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d;
}
} // namespace

TEST(Checkpoint, RoundTripIsExact) {
  const fs::path d = fresh_dir("sloshsph_ckpt_rt");
  fs::create_directories(d);
  const std::string f = (d / "c.h5").string();
  write_checkpoint(f, sample(0.125));
  const CheckpointData back = read_checkpoint(f);
  EXPECT_EQ(back.reals, sample(0.125).reals);
  EXPECT_EQ(back.ints, sample(0.125).ints);
  EXPECT_EQ(back.scalars, sample(0.125).scalars);
  EXPECT_EQ(back.text, sample(0.125).text);
  EXPECT_FALSE(fs::exists(f + ".tmp"));
}

TEST(Checkpoint, StoreKeepsTheLastTwo) {
  CheckpointStore store(fresh_dir("sloshsph_ckpt_rot").string());
  for (int k = 0; k < 4; ++k) store.write(sample(k));
  const auto files = store.files();
  ASSERT_EQ(files.size(), 2u);
  CheckpointData d;
  std::vector<std::string> warnings;
  EXPECT_EQ(store.latest_valid(d, warnings), files[0]);
  EXPECT_EQ(d.scalar("t"), 3.0);
  EXPECT_TRUE(warnings.empty());
}

TEST(Checkpoint, TruncatedFileIsRefusedAndThePreviousUsed) {
  CheckpointStore store(fresh_dir("sloshsph_ckpt_trunc").string());
  store.write(sample(1));
  const std::string newest = store.write(sample(2));
  fs::resize_file(newest, fs::file_size(newest) / 2);
  EXPECT_THROW(read_checkpoint(newest), std::runtime_error);
  CheckpointData d;
  std::vector<std::string> warnings;
  const std::string used = store.latest_valid(d, warnings);
  EXPECT_NE(used, newest);
  EXPECT_EQ(d.scalar("t"), 1.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(newest), std::string::npos) << warnings[0];
}

TEST(Checkpoint, CorruptedDataIsRefusedByTheChecksum) {
  const fs::path d = fresh_dir("sloshsph_ckpt_corrupt");
  fs::create_directories(d);
  const std::string f = (d / "c.h5").string();
  CheckpointData data = sample(0.5);
  data.reals["r"].assign(1000, 0.25); // a recognisable block of bytes to damage
  write_checkpoint(f, data);
  std::string bytes;
  {
    std::ifstream in(f, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const double quarter = 0.25;
  const std::string pattern(reinterpret_cast<const char*>(&quarter), sizeof quarter);
  const auto at = bytes.find(pattern + pattern);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] ^= 0x10;
  std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
  try {
    read_checkpoint(f);
    FAIL() << "a corrupted checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

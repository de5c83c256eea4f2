// Checkpoint files: round trip, atomic rotation of the last two, and refusal of truncated or
// corrupted files with the file named, falling back to the previous checkpoint.
#include "io/checkpoint.hpp"
#include "io/hdf5_util.hpp"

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

// Arrays written by rows (how a run writes them, each rank its share): the file records the row
// count and the widths, and reads back the same; a wrong array length is refused, naming it.
TEST(Checkpoint, ByRowsRoundTripAndSizeChecks) {
  const fs::path d = fresh_dir("sloshsph_ckpt_rows");
  fs::create_directories(d);
  const std::string f = (d / "c.h5").string();
  CheckpointData data;
  data.rows = Rows::all(3);
  data.reals["r"] = {1, 2, 3, 4, 5, 6};
  data.scalars["width_r"] = 2;
  data.ints["id"] = {0, 1, 2};
  data.text = "x";
  write_checkpoint(f, data);
  const CheckpointData back = read_checkpoint(f);
  EXPECT_EQ(back.rows.offset, 0u);
  EXPECT_EQ(back.rows.count, 3u);
  EXPECT_EQ(back.rows.total, 3u);
  EXPECT_EQ(back.reals, data.reals);
  EXPECT_EQ(back.ints, data.ints);
  EXPECT_EQ(back.scalar("rows"), 3.0);
  data.reals["r"].pop_back();
  try {
    write_checkpoint(f, data);
    FAIL() << "an array of the wrong length was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'r' holds 5 values, not 3 rows of 2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_checkpoint(f).reals.at("r").size(), 6u); // the file before is untouched
}

// The rows of a share: every row once, in order, for any number of processes.
TEST(Checkpoint, SharesCoverTheRowsOnce) {
  for (std::size_t n : {0u, 1u, 7u, 1000u})
    for (int P = 1; P <= 5; ++P) {
      std::size_t next = 0;
      for (int r = 0; r < P; ++r) {
        const Rows s = Rows::share(n, r, P);
        EXPECT_EQ(s.offset, next);
        EXPECT_EQ(s.total, n);
        next += s.count;
      }
      EXPECT_EQ(next, n);
    }
}

// A checkpoint of an earlier version: whole arrays and an FNV-1a checksum over the names and bytes
// in the maps' order (its format, written here by hand). It still reads, and still verifies.
TEST(Checkpoint, AnEarlierVersionsFileReads) {
  using namespace h5util;
  const fs::path d = fresh_dir("sloshsph_ckpt_old");
  fs::create_directories(d);
  const std::string f = (d / "c.h5").string();
  const CheckpointData data = sample(0.75);
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  const auto add_name = [&](const std::string& k) { add(k.data(), k.size() + 1); };
  for (const auto& [k, v] : data.reals) add_name(k), add(v.data(), 8 * v.size());
  for (const auto& [k, v] : data.ints) add_name(k), add(v.data(), 8 * v.size());
  for (const auto& [k, v] : data.scalars) add_name(k), add(&v, 8);
  add_name(data.text);
  const auto write = [&](std::uint64_t sum) {
    H5Quiet quiet;
    const H5Check c{f};
    H5Id file = create_file(c, f, "creating");
    const auto bytes = [&](const char* name, const std::string& b) {
      write_dataset(c, file.get(), name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, b.data(), b.size(), 1, 0);
    };
    bytes("names_real", "r\n");
    bytes("names_int", "id\n");
    bytes("names_scalar", "t\n");
    bytes("case", data.text);
    write_dataset(c, file.get(), "scalars", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &data.scalars.at("t"), 1, 1, 0);
    const auto& r = data.reals.at("r");
    const auto& id = data.ints.at("id");
    write_dataset(c, file.get(), "r_r", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, r.data(), r.size(), 1, 0);
    write_dataset(c, file.get(), "i_id", H5T_STD_I64LE, H5T_NATIVE_INT64, id.data(), id.size(), 1, 0);
    write_scalar_attribute(c, file.get(), "checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
  };
  write(h);
  const CheckpointData back = read_checkpoint(f);
  EXPECT_EQ(back.reals, data.reals);
  EXPECT_EQ(back.ints, data.ints);
  EXPECT_EQ(back.rows.total, 0u); // whole arrays
  write(h + 1);
  EXPECT_THROW(read_checkpoint(f), std::runtime_error);
}

#pragma once
// Checkpoint files: a flat, named container of double and int64 arrays and double scalars plus
// one text (the effective case), in HDF5, written atomically (temporary name, fsync, rename) and
// guarded by a checksum over everything stored. The solver decides what goes in; this layer
// knows no solver types. Several processes write and read one file together (file_group.hpp),
// each its own rows of the arrays.
#include "io/file_group.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sloshsph {

struct CheckpointData {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
  std::map<std::string, double> scalars;
  std::string text; // the effective case file
  // Per-row arrays: when rows.total > 0, every array holds rows [rows.offset, rows.offset +
  // rows.count) of rows.total, with scalars["width_<name>"] values per row (1 if absent). When
  // rows.total == 0 the arrays are whole (one process; a checkpoint of an earlier version).
  Rows rows;

  double scalar(const std::string& name) const;                            // throws if missing
  const std::vector<double>& real(const std::string& name) const;          // throws if missing
  const std::vector<std::int64_t>& integer(const std::string& name) const; // throws if missing
};

// Writes <path> atomically. std::runtime_error naming the file on any failure (full disk
// included); the previous file of that name is then untouched. A group writes it together
// (collective): each process its data.rows, the scalars and the text (the same on all) by rank 0.
void write_checkpoint(const std::string& path, const CheckpointData& data, const FileGroup& group = {});

// Reads and verifies <path>. std::runtime_error naming the file when it is missing, truncated,
// not a checkpoint, or its checksum does not match. In a group (collective) each process reads its
// share of the rows (Rows::share) of a checkpoint written by rows, and all of an older one.
CheckpointData read_checkpoint(const std::string& path, const FileGroup& group = {});

// Rotating pair in a folder: write() stores checkpoint_<seq>.h5 and deletes all but the newest
// two; latest_valid() returns the newest that reads and verifies, falling back to the older one
// (reasons for refusing a file are appended to `warnings`).
class CheckpointStore {
 public:
  explicit CheckpointStore(std::string directory, FileGroup group = {});
  std::string write(const CheckpointData& data); // returns the path written
  // Empty path if none is usable.
  std::string latest_valid(CheckpointData& out, std::vector<std::string>& warnings) const;
  std::vector<std::string> files() const; // newest first
  const std::string& directory() const { return dir_; }

 private:
  std::string dir_;
  FileGroup group_;
};

} // namespace sloshsph

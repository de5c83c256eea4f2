#pragma once
// Particle snapshots: one HDF5 file per output time plus an XDMF index that ParaView opens as a time series.
//   <directory>/snap_<index:06d>.h5   /position (n x 3), /<field> (n or n x components), /<int field> (n),
//                                     /connectivity (n: 0..n-1, the vertex cells for the XDMF topology),
//                                     root attributes time (s), step, index, dim
//   <directory>/snapshots.xdmf        XDMF 3 Temporal Collection of all snapshots written so far
// Layout and how to read it from Python: docs/output_formats.md.
#include "io/file_group.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sloshsph {

// n * components doubles, interleaved per particle (x0 y0 z0 x1 y1 z1 ...). components: 1 (Scalar),
// 3 (Vector; 2D callers pad the y component with 0) or 9 (Tensor, row-major 3 x 3).
struct SnapshotField {
  std::string name; // [A-Za-z_][A-Za-z0-9_]*, not "position" or "connectivity"; unique within a snapshot
  int components;
  const double* data;
};

// One value per particle (ids, flags, kinds).
struct SnapshotIntField {
  std::string name;
  const std::int64_t* data;
};

// One array of a recorded snapshot, as listed in snapshots.xdmf.
struct SnapshotArray {
  std::string name;     // dataset /<name>
  int components = 1;   // 1, 3 or 9
  bool integer = false; // int64 (from a SnapshotIntField) rather than double
};

// One snapshot as listed in snapshots.xdmf.
struct SnapshotRecord {
  int index = 0;
  double time = 0.0; // s
  long step = 0;
  std::string file;                  // the .h5 file name, relative to the directory of the .xdmf
  std::size_t n = 0;                 // particles
  std::vector<SnapshotArray> arrays; // the fields, then the int fields, in the order written (not position
                                     // nor connectivity)
};

// The contents of a snapshots.xdmf written by SnapshotWriter.
struct SnapshotIndex {
  int dim = 0;
  std::vector<SnapshotRecord> records; // in index order
};

// Not thread-safe, like the HDF5 library under it: call write() from one thread, outside OpenMP regions.
class SnapshotWriter {
 public:
  // `directory` is created if missing. When it already holds a snapshots.xdmf (a restarted run), its records
  // are kept and later writes extend that series; its dim must equal `dim` (else std::runtime_error).
  // dim: 2 or 3 (std::invalid_argument otherwise).
  // A group of processes (file_group.hpp) writes each file together; rank 0 keeps the index.
  SnapshotWriter(const std::string& directory, int dim, FileGroup group = {});

  // Writes <directory>/snap_<index:06d>.h5 (through a temporary file, renamed when complete), then rewrites
  // snapshots.xdmf atomically. Records with an index >= `index` are superseded and dropped from the series
  // (a run restarted from an earlier checkpoint rewrites them). position3: n x 3 doubles.
  // std::invalid_argument for bad arguments (index < 0, null data with n > 0, components not 1/3/9, bad or
  // duplicate names); std::runtime_error naming the file and dataset when an HDF5 call or a write fails.
  void write(int index, double time, long step, std::size_t n, const double* position3,
             const std::vector<SnapshotField>& fields, const std::vector<SnapshotIntField>& int_fields) {
    write(index, time, step, Rows::all(n), position3, fields, int_fields);
  }
  // The same written by a group (collective): each process gives its `rows` of the rows.total
  // particles (the data point to rows.count of them).
  void write(int index, double time, long step, Rows rows, const double* position3,
             const std::vector<SnapshotField>& fields, const std::vector<SnapshotIntField>& int_fields);

  // gzip level of the datasets: 0 = none, 1..9; default 1. Ignored (no compression) when the HDF5 library
  // has no deflate encoder. The byte-shuffle filter goes with it.
  void set_compression(int gzip_level);

  const std::vector<SnapshotRecord>& records() const { return records_; }
  int next_index() const { return records_.empty() ? 0 : records_.back().index + 1; }
  int dim() const { return dim_; }
  const std::string& directory() const { return directory_; }
  std::string xdmf_path() const;
  static std::string file_name(int index); // "snap_000042.h5"

  // Parses a snapshots.xdmf written by this class. std::runtime_error (naming the file) when it cannot be read
  // or is not of that form.
  static SnapshotIndex read_index(const std::string& xdmf_path);

 private:
  void write_xdmf() const;

  std::string directory_;
  int dim_;
  FileGroup group_;
  int gzip_level_ = 1;
  std::vector<SnapshotRecord> records_;
};

} // namespace sloshsph

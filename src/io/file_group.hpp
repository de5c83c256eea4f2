#pragma once
// The processes that write or read one HDF5 file together (parallel HDF5, MPI-IO), and the rows of
// the per-particle datasets each of them holds. One process without mpirun is the default: no
// MPI, the serial file driver, all rows.
#include <cstddef>

namespace sloshsph {

struct FileGroup {
  // The MPI communicator as its Fortran handle (MPI_Comm_c2f), so that headers need no <mpi.h>;
  // -1: this process alone.
  int comm = -1;
  int rank = 0, size = 1;
  bool parallel() const { return comm >= 0; }
};

// This process's rows [offset, offset + count) of the `total` rows of a per-particle dataset.
struct Rows {
  std::size_t offset = 0, count = 0, total = 0;
  static Rows all(std::size_t n) { return {0, n, n}; }
  // Process r of P holds [total r / P, total (r + 1) / P): the split of a file's rows (and of the
  // particles read from a checkpoint) over the processes reading it.
  static Rows share(std::size_t total, int r, int P) {
    const auto at = [&](int k) { return total * static_cast<std::size_t>(k) / static_cast<std::size_t>(P); };
    return {at(r), at(r + 1) - at(r), total};
  }
};

} // namespace sloshsph

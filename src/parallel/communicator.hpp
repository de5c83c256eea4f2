#pragma once
// The processes of a run (MPI_COMM_WORLD) and the reductions that keep a run bitwise independent
// of how many there are: sums are exact (ExactSum: the limbs are added as integers across ranks,
// which is associative), extrema are exact anyway. One process without mpirun is rank 0 of 1.
// Only this file and communicator.cpp see MPI.
#include "parallel/exact_sum.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sloshsph {

class Communicator {
 public:
  // MPI_Init on construction (singleton start when not under mpirun), MPI_Finalize on destruction;
  // one per process.
  Communicator(int* argc, char*** argv);
  ~Communicator();
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // The sum over all ranks of their partial sums, rounded once: the same bits on every rank and for
  // any number of ranks.
  double sum(const ExactSum& partial) const;
  double max(double x) const;
  double min(double x) const;
  // Sends `out` (fixed-size records grouped by destination: send_count[r] of them for rank r) and
  // returns what arrives (recv_count[r] records from rank r, in rank order). Collective.
  std::vector<std::uint8_t> alltoall_records(const std::vector<std::uint8_t>& out, std::size_t record_size,
                                             const std::vector<int>& send_count,
                                             const std::vector<int>& recv_count) const;
  // The counts each rank will receive from each (MPI_Alltoall of send_count). Collective.
  std::vector<int> counts_to_receive(const std::vector<int>& send_count) const;
  // "MPI: <library version>", for the summary and --version.
  static std::string library();

 private:
  int rank_ = 0, size_ = 1;
};

} // namespace sloshsph

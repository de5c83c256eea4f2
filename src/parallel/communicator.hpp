#pragma once
// The processes of a run (MPI_COMM_WORLD) and the reductions that keep a run bitwise independent
// of how many there are: sums are exact (ExactSum: the limbs are added as integers across ranks,
// which is associative), extrema are exact anyway. One process without mpirun is rank 0 of 1.
// Only this file and communicator.cpp see MPI, and the parallel HDF5 calls of io/.
#include "io/file_group.hpp"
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
  // The same for n sums at once, in one MPI_Allreduce (a stage has some twenty): out[k] is the
  // global sum of partial[k].
  void sum(const ExactSum* partial, double* out, std::size_t n) const;
  double max(double x) const;
  void max(double* x, std::size_t n) const; // in place, one MPI_Allreduce
  // In place, one MPI_Allreduce: the sums of counts held as doubles, exact (integers below 2^53)
  // in any order.
  void sum_counts(double* x, std::size_t n) const;
  double min(double x) const;
  // Sends `out` (fixed-size records grouped by destination: send_count[r] of them for rank r) and
  // returns what arrives (recv_count[r] records from rank r, in rank order). Collective, but only
  // ranks with something to send or receive exchange messages (point to point).
  std::vector<std::uint8_t> alltoall_records(const std::vector<std::uint8_t>& out, std::size_t record_size,
                                             const std::vector<int>& send_count,
                                             const std::vector<int>& recv_count) const;
  // The counts each rank will receive from each (MPI_Alltoall of send_count). Collective.
  std::vector<int> counts_to_receive(const std::vector<int>& send_count) const;
  // All ranks, as the group that writes a snapshot or checkpoint together with MPI-IO.
  FileGroup file_group() const;
  // The load imbalance (the largest rank's work over the mean) above which a run rebalances when
  // it sorts its particles (every 25 steps; `run --rebalance-above`). The results do not depend on it.
  double rebalance_above() const { return rebalance_above_; }
  void set_rebalance_above(double x) { rebalance_above_ = x; }
  // Ends every process of the run at once with `code` (a fault on one rank: the others would wait
  // forever in the next collective). Checkpoints are written by rename, so the last one is intact.
  [[noreturn]] void abort(int code) const;
  // "MPI: <library version>", for the summary and --version.
  static std::string library();
  // True when this process was started by mpirun (or srun): only then is MPI initialised, so one
  // process without mpirun behaves as before, with no MPI at all.
  static bool launched();

 private:
  int rank_ = 0, size_ = 1;
  double rebalance_above_ = 1.05;
};

} // namespace sloshsph

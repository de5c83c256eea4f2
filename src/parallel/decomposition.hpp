#pragma once
// The split of the particles over the ranks: recursive coordinate bisection (Zoltan's RCB,
// Debian's libtrilinos-zoltan-dev), each particle weighted by its work (its row length), and the
// migration of particles to their new ranks. Results do not depend on the split
// (docs/notes/mpi_design.md); the split only decides the balance of the work.
#include "parallel/communicator.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

struct Zoltan_Struct;

namespace sloshsph {

class Decomposition {
 public:
  Decomposition(const Communicator& comm, int dim);
  ~Decomposition();
  Decomposition(const Decomposition&) = delete;
  Decomposition& operator=(const Decomposition&) = delete;

  // The rank each of this rank's n points belongs to (xyz: dim per point; weight: the work of
  // each, > 0), by RCB over the points of all ranks. Collective.
  std::vector<int> partition(const std::vector<double>& xyz, const std::vector<double>& weight);
  // The rank whose box holds the point x (after a partition). A point on a cut belongs to the
  // boxes on both sides; owner() names one of them, and partition() may have put it in the other.
  int owner(const double* x) const;
  // This rank's box (after a partition): lo[a] <= x[a] <= hi[a] for its points, unbounded sides
  // at +-huge.
  void box(double lo[3], double hi[3]) const;
  // max over ranks of their load / the mean load (1 = balanced), for the given local weights. Collective.
  double imbalance(const std::vector<double>& weight) const;

 private:
  const Communicator& comm_;
  int dim_;
  Zoltan_Struct* zz_ = nullptr;
  // What Zoltan's callbacks read during partition().
  const std::vector<double>* xyz_ = nullptr;
  const std::vector<double>* weight_ = nullptr;
  std::size_t gid_offset_ = 0; // this rank's first global id of Zoltan's objects
  friend struct DecompositionCallbacks;
};

// Moves fixed-size records between ranks: record i (bytes [i * size, (i + 1) * size) of data) goes
// to rank dest[i]. Returns what this rank receives, ordered by source rank, then by the order at
// the source: deterministic for a given input. Collective.
std::vector<std::uint8_t> migrate(const Communicator& comm, const std::vector<std::uint8_t>& data,
                                  std::size_t record_size, const std::vector<int>& dest);

} // namespace sloshsph

#pragma once
// The halo of a rank: copies of the other ranks' particles within a width of its box (the width
// of the neighbour list, l (1 + skin)). A HaloPlan, made when the neighbour list is built, says
// which local particles go to which rank; exchange() then sends any fields of them, as fixed-size
// records, as often as a stage needs (docs/notes/mpi_design.md, "The exchanges of a stage").
// Received records come ordered by source rank, then by index at the source: deterministic.
#include "parallel/communicator.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sloshsph {

struct HaloPlan {
  std::vector<std::size_t> send_index; // local particles to send, grouped by destination rank
  std::vector<int> send_count;         // how many to each rank
  std::vector<int> recv_count;         // how many from each rank
  std::size_t received() const;        // the halo's size on this rank
};

// The plan for the n = xyz.size() / dim local points: each goes to every other rank whose box is
// closer than width. `lo`, `hi`: this rank's box, which must hold its points; a Decomposition's cut
// box holds them only right after the migration, so a run gives the box of its owned particles as
// they are (bounding_box), which holds them at any time. Collective.
HaloPlan plan_halo(const Communicator& comm, const double lo[3], const double hi[3], const std::vector<double>& xyz,
                   int dim, double width);
// The smallest box [lo, hi] that holds the n = xyz.size() / dim points (empty, lo > hi, for none);
// the axes from dim to 3 unbounded.
void bounding_box(const std::vector<double>& xyz, int dim, double lo[3], double hi[3]);

// Sends record i (bytes [i size, (i + 1) size) of records, one per local particle) as the plan
// says; returns the halo's records. Collective.
std::vector<std::uint8_t> exchange(const Communicator& comm, const HaloPlan& plan,
                                   const std::vector<std::uint8_t>& records, std::size_t record_size);

} // namespace sloshsph

#pragma once
// Particle storage: one array per field (structure of arrays).
//
// Index ranges, in this order: [0, n_owned) the fluid particles this process integrates (owned);
// [n_owned, wall_begin()) halo copies of other processes' particles (MPI; none yet, n_halo = 0);
// [wall_begin(), size()) the wall model's images (ghosts). Halo and wall particles only act as
// neighbours. Every array that a pair loop reads for a neighbour j spans the whole range; arrays
// only the owner needs (rates, RK4 registers) live in the scheme and the integrator.
//
// Who writes what in a stage (see ARCHITECTURE.md):
//   integrator      -> r, u, rho (owned)             the state
//   scheme (EOS)    -> p, V (owned)
//   walls           -> every field of the ghost range, from its source particle
//   gradient pass   -> grad_rho, normD, lambda, du of (9) (owned); <grad u>^L itself is not
//                      kept (DeltaLesSph::velocity_gradient recomputes it for snapshots)
//   surface pass    -> normal, free_surface, du treated at the free surface (owned)
#include "core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sloshsph {

// What a neighbour is to the scheme: a fluid particle (owned or halo), a periodic image of one
// (a fluid pair too), or a wall image (its pairs are the wall's pressure work, friction and load).
enum NeighbourKind : char { Fluid = 0, PeriodicImage = 1, WallImage = 2 };

// The order of a wall or periodic image of a particle of order `source` (below 2^59): after every
// fluid particle, by source, then by which of the source's images it is (below 16).
constexpr std::uint64_t image_order_flag = std::uint64_t{1} << 63;
inline std::uint64_t image_order(std::uint64_t source, unsigned image) {
  return image_order_flag | (source << 4) | image;
}

template <int Dim> struct Particles {
  // ---- identity and state (integrated) ----
  std::vector<Id> id; // stable global id; ghosts carry their source's id
  // The key neighbour rows are sorted by (NeighbourList), the same on every process whatever the
  // split: (cell, id) of the last Simulation::sort_by_cell for fluid particles, which on one process
  // increases with the index; image_order for images. Zero where nothing sets it (tests).
  std::vector<std::uint64_t> order;
  std::vector<Vec<Dim>> r; // m, position in the tank frame
  std::vector<Vec<Dim>> u; // m/s, velocity in the tank frame
  std::vector<double> rho; // kg/m^3
  std::vector<double> m;   // kg, constant
  // ---- derived per stage ----
  std::vector<double> p;            // Pa, state equation (3)
  std::vector<double> V;            // m^3, m / rho
  std::vector<Vec<Dim>> grad_rho;   // kg/m^4, <grad rho>^L, eq. (7)
  std::vector<double> normD;        // 1/s, ||D|| = sqrt(2 D:D)
  std::vector<double> lambda;       // smallest eigenvalue of L, eq. (7)
  std::vector<Vec<Dim>> normal;     // outward free-surface normal (0 where undefined)
  std::vector<char> free_surface;   // 1 on the free surface (docs/scheme.md, section 3)
  std::vector<Vec<Dim>> du;         // m/s, shifting velocity, eq. (9)
  std::vector<Vec<Dim>> u_inviscid; // m/s, wall range only: the velocity the inviscid terms see,
                                    // as the wall model sets it (a mirror image's free-slip one)
  // ---- ghost bookkeeping (range [n_owned, size())) ----
  std::vector<std::size_t> source; // owned particle a ghost images
  std::vector<unsigned> flip;      // bit a set: mirrored across a wall normal to axis a
  std::vector<char> kind;          // NeighbourKind: how the scheme books a pair with this particle

  std::size_t n_owned = 0;
  std::size_t n_halo = 0; // copies of particles owned elsewhere (MPI); none yet

  std::size_t size() const { return r.size(); }
  std::size_t wall_begin() const { return n_owned + n_halo; }
  std::size_t n_wall() const { return size() - wall_begin(); }
  std::size_t n_ghost() const { return size() - n_owned; } // halo and wall: every neighbour-only particle

  // Resizes every per-particle array; keeps [0, min(old, n)).
  void resize(std::size_t n) {
    for_each_array([n](auto& v) { resize_with_headroom(v, n); });
  }
  // Gives back the room beyond size() (after the initial fill, which grows by appending).
  void shrink_to_fit() {
    for_each_array([](auto& v) { v.shrink_to_fit(); });
  }

 private:
  template <class Fn> void for_each_array(Fn&& fn) {
    fn(id);
    fn(order);
    fn(r);
    fn(u);
    fn(rho);
    fn(m);
    fn(p);
    fn(V);
    fn(grad_rho);
    fn(normD);
    fn(lambda);
    fn(normal);
    fn(free_surface);
    fn(du);
    fn(u_inviscid);
    fn(source);
    fn(flip);
    fn(kind);
  }
};

} // namespace sloshsph

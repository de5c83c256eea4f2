#pragma once
// What the scheme asks of the other processes of a run split over MPI ranks (issue 53), at the
// points of a stage where a pass reads what another rank's particles hold
// (docs/notes/mpi_design.md, "The exchanges of a stage"). The scheme knows no MPI: one process
// uses LocalSync, which does nothing; src/parallel implements it for ranks. Each call fills the
// halo range [n_owned, wall_begin()) of Particles with copies of the named fields of the particles
// other ranks own, in the same order every time until the next plan().
#include "core/types.hpp"
#include "parallel/exact_sum.hpp"
#include "particles/particles.hpp"

#include <cstddef>

namespace sloshsph {

template <int Dim> class HaloSync {
 public:
  virtual ~HaloSync() = default;
  // True on every rank when it is true on all (the neighbour list's validity, a global decision).
  virtual bool all(bool local) const = 0;
  // A new halo: the other ranks' particles within `width` of this rank's owned ones; drops the
  // halo and the images, and resizes the halo range to it (before the images are made).
  virtual void plan(Particles<Dim>& P, double width) = 0;
  // id, order, r, u, rho, m, free_surface of the halo (the state, before the equation of state).
  virtual void state(Particles<Dim>& P) const = 0;
  // lambda, grad_rho, normD of the halo (after the gradient pass).
  virtual void gradients(Particles<Dim>& P) const = 0;
  // normal, free_surface of the halo (after the free-surface flags).
  virtual void surface(Particles<Dim>& P) const = 0;
  // du of the halo (after its free-surface treatment, or held).
  virtual void shifting(Particles<Dim>& P) const = 0;
  // The global sums and maxima of a stage, in place: every rank gets the same bits.
  virtual void sum(ExactSum* sums, std::size_t n) const = 0;
  virtual void max(double* x, std::size_t n) const = 0;
};

// One process: no halo, nothing to exchange, the local sums are the global ones.
template <int Dim> class LocalSync final : public HaloSync<Dim> {
 public:
  bool all(bool local) const override { return local; }
  void plan(Particles<Dim>& P, double) override {
    P.n_halo = 0;
    P.resize(P.n_owned);
  }
  void state(Particles<Dim>&) const override {}
  void gradients(Particles<Dim>&) const override {}
  void surface(Particles<Dim>&) const override {}
  void shifting(Particles<Dim>&) const override {}
  void sum(ExactSum*, std::size_t) const override {}
  void max(double*, std::size_t) const override {}
};

} // namespace sloshsph

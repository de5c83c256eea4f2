#pragma once
// The scheme's HaloSync (scheme/halo_sync.hpp) across MPI ranks: the halo of a rank is the other
// ranks' owned particles within a width of its box (parallel/halo.hpp), received in the order of
// the plan (by source rank, then by index at the source), so every exchange of a stage fills the
// halo range [n_owned, wall_begin()) the same way until the next plan. Each exchange sends only the
// fields the next pass reads of a neighbour (docs/notes/mpi_design.md). The sums are exact across
// ranks (Communicator::sum), the maxima exact anyway: the scheme's results do not depend on the
// split (tests/parallel/mpi_scheme.cpp).
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/halo.hpp"
#include "scheme/halo_sync.hpp"

#include <cstring>
#include <vector>

namespace sloshsph {

template <int Dim> class MpiHaloSync final : public HaloSync<Dim> {
 public:
  // dec: the partition the owned particles were migrated by (its boxes hold them).
  MpiHaloSync(const Communicator& comm, const Decomposition& dec) : comm_(comm), dec_(dec) {}

  bool all(bool local) const override { return comm_.min(local ? 1.0 : 0.0) > 0.5; }

  void plan(Particles<Dim>& P, double width) override {
    P.n_halo = 0;
    P.resize(P.n_owned);
    std::vector<double> xyz(P.n_owned * Dim);
    for (std::size_t i = 0; i < P.n_owned; ++i)
      for (int a = 0; a < Dim; ++a) xyz[i * Dim + a] = P.r[i][a];
    plan_ = plan_halo(comm_, dec_, xyz, Dim, width);
    P.n_halo = plan_.received();
    P.resize(P.n_owned + P.n_halo);
  }
  void state(Particles<Dim>& P) const override {
    send(P, &Particles<Dim>::id, &Particles<Dim>::order, &Particles<Dim>::r, &Particles<Dim>::u, &Particles<Dim>::rho,
         &Particles<Dim>::m, &Particles<Dim>::free_surface);
  }
  void gradients(Particles<Dim>& P) const override {
    send(P, &Particles<Dim>::lambda, &Particles<Dim>::grad_rho, &Particles<Dim>::normD);
  }
  void surface(Particles<Dim>& P) const override { send(P, &Particles<Dim>::normal, &Particles<Dim>::free_surface); }
  void shifting(Particles<Dim>& P) const override { send(P, &Particles<Dim>::du); }

  void sum(ExactSum* sums, std::size_t n) const override {
    for (std::size_t k = 0; k < n; ++k) {
      const double s = comm_.sum(sums[k]); // the global sum, rounded once
      sums[k] = ExactSum{};
      sums[k].add(s);
    }
  }
  void max(double* x, std::size_t n) const override {
    for (std::size_t k = 0; k < n; ++k) x[k] = comm_.max(x[k]);
  }

 private:
  // The fields f... of the plan's particles into the halo range, as one record per particle.
  template <class... T> void send(Particles<Dim>& P, std::vector<T> Particles<Dim>::*... f) const {
    const std::size_t size = (0 + ... + sizeof(T));
    std::vector<std::uint8_t> out(plan_.send_index.size() * size);
    std::uint8_t* o = out.data();
    for (const std::size_t i : plan_.send_index)
      ((std::memcpy(o, static_cast<const void*>(&(P.*f)[i]), sizeof(T)), o += sizeof(T)), ...);
    const std::vector<std::uint8_t> in = comm_.alltoall_records(out, size, plan_.send_count, plan_.recv_count);
    const std::uint8_t* q = in.data();
    for (std::size_t h = P.n_owned; h < P.n_owned + P.n_halo; ++h)
      ((std::memcpy(static_cast<void*>(&(P.*f)[h]), q, sizeof(T)), q += sizeof(T)), ...); // plain bytes of a field
  }

  const Communicator& comm_;
  const Decomposition& dec_;
  HaloPlan plan_;
};

} // namespace sloshsph

#pragma once
// The scheme's HaloSync (scheme/halo_sync.hpp) across MPI ranks: the halo of a rank is the other
// ranks' owned particles within a width of the box of its owned particles as they are at the plan
// (not the cut box of the last migration, which they leave as they move), received in the order of
// the plan (by source rank, then by index at the source), so every exchange of a stage fills the
// halo range [n_owned, wall_begin()) the same way until the next plan. Each exchange sends only the
// fields the next pass reads of a neighbour (docs/notes/mpi_design.md). The sums are exact across
// ranks (Communicator::sum), the maxima exact anyway: the scheme's results do not depend on the
// split (tests/parallel/mpi_scheme.cpp).
#include "parallel/communicator.hpp"
#include "parallel/halo.hpp"
#include "parallel/records.hpp"
#include "scheme/halo_sync.hpp"

#include <chrono>
#include <vector>

namespace sloshsph {

template <int Dim> class MpiHaloSync final : public HaloSync<Dim> {
 public:
  explicit MpiHaloSync(const Communicator& comm) : comm_(comm) {}

  bool all(bool local) const override {
    const Timed t(*this);
    return comm_.min(local ? 1.0 : 0.0) > 0.5;
  }

  void plan(Particles<Dim>& P, double width) override {
    const Timed t(*this);
    P.n_halo = 0;
    P.resize(P.n_owned);
    std::vector<double> xyz(P.n_owned * Dim);
    for (std::size_t i = 0; i < P.n_owned; ++i)
      for (int a = 0; a < Dim; ++a) xyz[i * Dim + a] = P.r[i][a];
    double lo[3], hi[3];
    bounding_box(xyz, Dim, lo, hi);
    plan_ = plan_halo(comm_, lo, hi, xyz, Dim, width);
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
    const Timed t(*this);
    std::vector<double> s(n);
    comm_.sum(sums, s.data(), n); // the global sums, each rounded once
    for (std::size_t k = 0; k < n; ++k) {
      sums[k] = ExactSum{};
      sums[k].add(s[k]);
    }
  }
  void max(double* x, std::size_t n) const override {
    const Timed t(*this);
    comm_.max(x, n);
  }

  // Wall seconds spent in the calls above (the exchanges and reductions, with the waiting for the
  // slowest rank), and the bytes of halo records this rank sent: the benchmark's communication.
  double seconds() const { return seconds_; }
  double bytes_sent() const { return bytes_; }

 private:
  // The fields f... of the plan's particles into the halo range, as one record per particle.
  template <class... T> void send(Particles<Dim>& P, std::vector<T> Particles<Dim>::*... f) const {
    const Timed t(*this);
    bytes_ += double(plan_.send_index.size() * record_size(f...));
    const std::vector<std::uint8_t> in = comm_.alltoall_records(pack_records(P, plan_.send_index, f...),
                                                                record_size(f...), plan_.send_count, plan_.recv_count);
    unpack_records(P, P.n_owned, in, f...);
  }

  struct Timed { // adds the wall time of its scope to seconds_
    const MpiHaloSync& s;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    explicit Timed(const MpiHaloSync& sync) : s(sync) {}
    ~Timed() { s.seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;
  };

  const Communicator& comm_;
  HaloPlan plan_;
  mutable double seconds_ = 0, bytes_ = 0;
};

} // namespace sloshsph

// Run under mpirun (tests/CMakeLists.txt: 1, 2 and 3 ranks): one evaluation of the scheme on
// particles split over the ranks by RCB, with the halo exchanges of MpiHaloSync, against the same
// evaluation on one process with every particle (each rank computes it too). A liquid block with a
// free surface in a no-slip box, disordered, moving and compressed at random, so that every term
// and the free-surface treatment act, and wall images of halo particles are needed. Every owned
// particle's rates and the stage's powers, loads and extrema must be the same bits, in 2D and 3D,
// in the default single-precision kernels and in double. Prints one line and exits 1 on a failure.
#include "boundary/walls.hpp"
#include "core/config.hpp"
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/mpi_halo_sync.hpp"
#include "scheme/delta_les_sph.hpp"

#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <vector>

namespace {
using namespace sloshsph;

template <class T> bool same(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

template <int Dim> struct Record {
  Id id;
  double r[Dim], u[Dim], rho, m;
};

template <int Dim> int check(const Communicator& comm, PairPrecision precision) {
  Config cfg;
  cfg.dim = Dim;
  cfg.N = 12;
  cfg.fill.height = 0.03;
  cfg.fluid.preset = "water";
  cfg.fluid.rho0 = 1000.0;
  cfg.fluid.nu = 1e-6;
  cfg.scheme.pair_precision = precision;
  const double dr = cfg.dr(), rho0 = cfg.fluid.rho0;
  Vec<Dim> box;
  if constexpr (Dim == 2) box << 0.06, 0.05;
  else box << 0.05, 0.03, 0.05;
  // The liquid: a lattice below the fill height, disordered; a random state of some m/s and 1%.
  std::vector<Record<Dim>> all;
  std::mt19937_64 gen(53);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int n[3] = {int(box[0] / dr), Dim == 3 ? int(box[1] / dr) : 1, int(cfg.fill.height / dr)};
  for (int a = 0; a < n[0]; ++a)
    for (int b = 0; b < n[1]; ++b)
      for (int c = 0; c < n[2]; ++c) {
        Record<Dim> p{};
        p.id = static_cast<Id>(all.size());
        const int k[3] = {a, Dim == 3 ? b : c, c};
        for (int d = 0; d < Dim; ++d) {
          p.r[d] = (k[d] + 0.5 + 0.2 * U(gen)) * dr;
          p.u[d] = 0.3 * U(gen);
        }
        p.rho = rho0 * (1.0 + 0.01 * U(gen));
        p.m = rho0 * std::pow(dr, Dim);
        all.push_back(p);
      }
  const MirrorWalls<Dim> walls(box, WallType::NoSlip, rho0, cfg.scheme.c0);
  auto to_particles = [](const std::vector<Record<Dim>>& recs) {
    Particles<Dim> P;
    P.resize(recs.size());
    P.n_owned = recs.size();
    for (std::size_t i = 0; i < recs.size(); ++i) {
      P.id[i] = recs[i].id;
      P.order[i] = static_cast<std::uint64_t>(recs[i].id); // a key that names the particle
      for (int d = 0; d < Dim; ++d) {
        P.r[i][d] = recs[i].r[d];
        P.u[i][d] = recs[i].u[d];
      }
      P.rho[i] = recs[i].rho;
      P.m[i] = recs[i].m;
    }
    return P;
  };
  // One process, every particle.
  Particles<Dim> Q = to_particles(all);
  DeltaLesSph<Dim> one(cfg);
  Rates<Dim> rq;
  StageReport eq;
  one.evaluate(Q, walls, BodyForce<Dim>(one.g_eff(Vec<Dim>::Zero())), rq, eq);
  // The split: rank k % P offers particle k, RCB decides.
  std::vector<Record<Dim>> offered;
  std::vector<double> xyz, w;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(comm.size())) == comm.rank()) {
      offered.push_back(all[k]);
      for (int d = 0; d < Dim; ++d) xyz.push_back(all[k].r[d]);
      w.push_back(1.0);
    }
  Decomposition dec(comm, Dim);
  const std::vector<int> dest = dec.partition(xyz, w);
  std::vector<std::uint8_t> bytes(offered.size() * sizeof(Record<Dim>));
  std::memcpy(bytes.data(), offered.data(), bytes.size());
  const std::vector<std::uint8_t> got = migrate(comm, bytes, sizeof(Record<Dim>), dest);
  std::vector<Record<Dim>> mine(got.size() / sizeof(Record<Dim>));
  std::memcpy(mine.data(), got.data(), got.size());
  Particles<Dim> P = to_particles(mine);
  DeltaLesSph<Dim> split(cfg);
  MpiHaloSync<Dim> sync(comm);
  split.set_halo_sync(&sync);
  Rates<Dim> rp;
  StageReport ep;
  split.evaluate(P, walls, BodyForce<Dim>(split.g_eff(Vec<Dim>::Zero())), rp, ep);
  // The comparison, particle by particle (by id) and for the stage's sums.
  std::map<Id, std::size_t> index;
  for (std::size_t i = 0; i < Q.n_owned; ++i) index[Q.id[i]] = i;
  int bad = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const std::size_t q = index.at(P.id[i]);
    if (!same(rp.drho[i], rq.drho[q]) || !same(rp.du[i], rq.du[q]) || !same(rp.dr[i], rq.dr[q]) ||
        !same(P.free_surface[i], Q.free_surface[q]) || !same(P.lambda[i], Q.lambda[q])) {
      if (bad++ == 0)
        std::printf("rank %d of %d, %dD: particle id %lld: rates differ (drho %.17g vs %.17g)\n", comm.rank(),
                    comm.size(), Dim, static_cast<long long>(P.id[i]), rp.drho[i], rq.drho[q]);
    }
  }
  for (std::size_t k = 0; k < n_powers; ++k)
    if (!same(ep.powers[k], eq.powers[k])) {
      std::printf("rank %d of %d, %dD: power %s differs: %.17g vs %.17g\n", comm.rank(), comm.size(), Dim,
                  std::string(power_names[k]).c_str(), ep.powers[k], eq.powers[k]);
      ++bad;
    }
  if (!same(ep.Fz_pairs, eq.Fz_pairs) || !same(ep.Fz_momentum, eq.Fz_momentum) || !same(ep.max_acc, eq.max_acc) ||
      !same(ep.max_visc, eq.max_visc) || !same(ep.max_stiffness, eq.max_stiffness) ||
      ep.n_free_surface != eq.n_free_surface) {
    std::printf("rank %d of %d, %dD: loads or extrema differ (F_z %.17g vs %.17g, surface %zu vs %zu)\n", comm.rank(),
                comm.size(), Dim, ep.Fz_pairs, eq.Fz_pairs, ep.n_free_surface, eq.n_free_surface);
    ++bad;
  }
  const double n_total = comm.sum([&] {
    ExactSum s;
    s.add(double(P.n_owned));
    return s;
  }());
  if (n_total != double(all.size())) {
    std::printf("rank %d: %g particles owned in all, not %zu\n", comm.rank(), n_total, all.size());
    ++bad;
  }
  if (eq.n_free_surface == 0 || !(std::abs(eq.powers[P_wall_pressure]) > 0) || (P.n_halo == 0 && comm.size() > 1)) {
    std::printf("rank %d: the case does not exercise the surface, the walls or the halo\n", comm.rank());
    ++bad;
  }
  if (comm.rank() == 0 && bad == 0)
    std::printf("%dD (%s): %zu particles on %d ranks, rates, powers and loads the same bits as one process\n", Dim,
                precision == PairPrecision::Double ? "double" : "single", all.size(), comm.size());
  return bad;
}
} // namespace

int main(int argc, char** argv) {
  Communicator comm(&argc, &argv);
  int bad = check<2>(comm, PairPrecision::Single) + check<3>(comm, PairPrecision::Single) +
            check<2>(comm, PairPrecision::Double);
  bad = static_cast<int>(comm.max(double(bad)));
  return bad == 0 ? 0 : 1;
}

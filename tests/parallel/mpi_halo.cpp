// Run under mpirun (tests/CMakeLists.txt: 1, 2 and 3 ranks): 20 000 points are split by RCB and
// migrated; then every rank's halo (width 0.05) must be exactly the points of the other ranks
// closer than the width to its box (brute force over all points), with their coordinates, ordered
// by source rank. Prints one line and exits 1 on a failure.
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/halo.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace {
struct Point {
  std::uint64_t id;
  double x[3];
  std::int32_t rank; // where it lives after the migration
};
template <class T> std::vector<T> decode(const std::vector<std::uint8_t>& b) {
  std::vector<T> v(b.size() / sizeof(T));
  std::memcpy(v.data(), b.data(), b.size());
  return v;
}
template <class T> std::vector<std::uint8_t> encode(const std::vector<T>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}
} // namespace

int main(int argc, char** argv) {
  using namespace sloshsph;
  Communicator comm(&argc, &argv);
  const int P = comm.size();
  const std::size_t n_total = 20000;
  const double width = 0.05;
  std::mt19937_64 gen(57);
  std::uniform_real_distribution<double> ux(0.0, 0.6), uy(0.0, 0.3), uz(0.0, 0.2);
  std::vector<Point> all(n_total), mine;
  for (std::size_t k = 0; k < n_total; ++k) {
    all[k] = Point{k, {ux(gen), uy(gen), uz(gen)}, -1};
    if (static_cast<int>(k % static_cast<std::size_t>(P)) == comm.rank()) mine.push_back(all[k]);
  }
  Decomposition dec(comm, 3);
  std::vector<double> xyz, w;
  for (const Point& p : mine) {
    xyz.insert(xyz.end(), p.x, p.x + 3);
    w.push_back(1.0);
  }
  std::vector<Point> owned = decode<Point>(migrate(comm, encode(mine), sizeof(Point), dec.partition(xyz, w)));
  xyz.clear();
  for (Point& p : owned) {
    p.rank = comm.rank();
    xyz.insert(xyz.end(), p.x, p.x + 3);
  }
  // Who owns what, for the brute force: every rank's ids.
  std::vector<std::uint64_t> ids;
  for (const Point& p : owned) ids.push_back(p.id);
  int n_mine = static_cast<int>(ids.size());
  std::vector<int> counts(static_cast<std::size_t>(P)), displ(static_cast<std::size_t>(P));
  MPI_Allgather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < P; ++r)
    displ[static_cast<std::size_t>(r)] =
        displ[static_cast<std::size_t>(r - 1)] + counts[static_cast<std::size_t>(r - 1)];
  std::vector<std::uint64_t> all_ids(n_total);
  MPI_Allgatherv(ids.data(), n_mine, MPI_UINT64_T, all_ids.data(), counts.data(), displ.data(), MPI_UINT64_T,
                 MPI_COMM_WORLD);
  for (int r = 0; r < P; ++r)
    for (int k = 0; k < counts[static_cast<std::size_t>(r)]; ++k)
      all[all_ids[static_cast<std::size_t>(displ[static_cast<std::size_t>(r)] + k)]].rank = r;

  double lo[3], hi[3];
  dec.box(lo, hi); // right after the migration the cut box holds the owned points
  const HaloPlan plan = plan_halo(comm, lo, hi, xyz, 3, width);
  const std::vector<Point> halo = decode<Point>(exchange(comm, plan, encode(owned), sizeof(Point)));

  std::vector<std::uint64_t> expected, got;
  for (const Point& p : all) {
    if (p.rank == comm.rank()) continue;
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = p.x[a] < lo[a] ? lo[a] - p.x[a] : (p.x[a] > hi[a] ? p.x[a] - hi[a] : 0.0);
      d2 += d * d;
    }
    if (d2 < width * width) expected.push_back(p.id);
  }
  bool data_ok = true, ordered = true;
  for (std::size_t k = 0; k < halo.size(); ++k) {
    const Point& p = halo[k];
    got.push_back(p.id);
    data_ok = data_ok && p.id < n_total && std::memcmp(p.x, all[p.id].x, sizeof(p.x)) == 0 && p.rank == all[p.id].rank;
    if (k > 0) ordered = ordered && halo[k - 1].rank <= p.rank;
  }
  std::sort(got.begin(), got.end());
  const bool same = got == expected; // expected is in id order
  const bool ok_here = same && data_ok && ordered && plan.received() == halo.size();
  const bool ok = comm.min(ok_here ? 1.0 : 0.0) == 1.0;
  ExactSum h;
  h.add(static_cast<double>(halo.size()));
  const double halo_total = comm.sum(h);
  if (comm.rank() == 0)
    std::printf(
        "mpi_halo: %d ranks, %.0f halo copies in all, each rank's halo the brute-force set with its data, "
        "ordered by source: %s\n",
        P, halo_total, ok ? "yes" : "NO");
  return ok ? 0 : 1;
}

// Run under mpirun (tests/CMakeLists.txt: 2 and 3 ranks): 20 000 weighted points spread over the
// ranks by index are split by RCB and migrated. Every point must arrive exactly once, on the rank
// whose box holds it (owner() agreeing, but for points on a cut), and the loads must balance. Prints one line and exits 1 on a failure.
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/exact_sum.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace {
struct Point {
  std::uint64_t id;
  double x[3];
  double w;
};
} // namespace

int main(int argc, char** argv) {
  using namespace sloshsph;
  Communicator comm(&argc, &argv);
  const std::size_t n_total = 20000;
  std::mt19937_64 gen(55);
  std::uniform_real_distribution<double> ux(0.0, 0.6), uy(0.0, 0.3), uz(0.0, 0.2);
  std::vector<Point> mine;
  for (std::size_t k = 0; k < n_total; ++k) {
    const Point p{k, {ux(gen), uy(gen), uz(gen)}, 1.0 + static_cast<double>(k % 5)};
    if (static_cast<int>(k % static_cast<std::size_t>(comm.size())) == comm.rank()) mine.push_back(p);
  }
  std::vector<double> xyz, w;
  for (const Point& p : mine) {
    xyz.insert(xyz.end(), p.x, p.x + 3);
    w.push_back(p.w);
  }
  Decomposition dec(comm, 3);
  const double before = dec.imbalance(w);
  const std::vector<int> dest = dec.partition(xyz, w);
  std::vector<std::uint8_t> bytes(mine.size() * sizeof(Point));
  std::memcpy(bytes.data(), mine.data(), bytes.size());
  const std::vector<std::uint8_t> got = migrate(comm, bytes, sizeof(Point), dest);
  std::vector<Point> after(got.size() / sizeof(Point));
  std::memcpy(after.data(), got.data(), got.size());
  // Every point arrives once: the count and the exact sums of the ids and their squares match.
  ExactSum count, ids, ids2;
  bool in_box = true;
  double lo[3], hi[3];
  dec.box(lo, hi);
  std::vector<double> w_after;
  for (const Point& p : after) {
    count.add(1.0);
    ids.add(static_cast<double>(p.id));
    ids2.add(static_cast<double>(p.id) * static_cast<double>(p.id));
    for (int a = 0; a < 3; ++a) in_box = in_box && lo[a] <= p.x[a] && p.x[a] <= hi[a];
    // owner() may name the box on the other side of a cut the point lies on, never another one.
    if (dec.owner(p.x) != comm.rank()) {
      bool on_cut = false;
      for (int a = 0; a < 3; ++a) on_cut = on_cut || p.x[a] == lo[a] || p.x[a] == hi[a];
      in_box = in_box && on_cut;
    }
    w_after.push_back(p.w);
  }
  const double n = comm.sum(count), s1 = comm.sum(ids), s2 = comm.sum(ids2);
  const double N = static_cast<double>(n_total);
  const bool all_once = n == N && s1 == N * (N - 1) / 2 && s2 == (N - 1) * N * (2 * N - 1) / 6;
  const bool boxes = comm.min(in_box ? 1.0 : 0.0) == 1.0;
  const double imbalance = dec.imbalance(w_after);
  const bool ok = all_once && boxes && imbalance < 1.05;
  if (comm.rank() == 0)
    std::printf(
        "mpi_decomposition: %d ranks, every point once: %s, each in its rank's box: %s, imbalance %.4f "
        "(before, by index: %.4f): %s\n",
        comm.size(), all_once ? "yes" : "NO", boxes ? "yes" : "NO", imbalance, before, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}

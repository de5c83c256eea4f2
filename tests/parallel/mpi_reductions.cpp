// Run under mpirun (tests/CMakeLists.txt: 1, 2 and 3 ranks): every rank sums its share of the same
// 100 000 terms (split by index modulo the rank count), and the global sum must have the bits of
// the one-process exact sum; so must the extrema. Prints one line and exits 1 on a mismatch.
#include "parallel/communicator.hpp"
#include "parallel/exact_sum.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

int main(int argc, char** argv) {
  using namespace sloshsph;
  Communicator comm(&argc, &argv);
  std::mt19937_64 gen(53);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-200, 200);
  std::vector<double> x(100000);
  for (double& v : x) v = std::ldexp(mant(gen), expo(gen));
  ExactSum all, mine;
  double lo = INFINITY, hi = -INFINITY, my_lo = INFINITY, my_hi = -INFINITY;
  for (std::size_t k = 0; k < x.size(); ++k) {
    all.add(x[k]);
    lo = std::min(lo, x[k]);
    hi = std::max(hi, x[k]);
    if (static_cast<int>(k % static_cast<std::size_t>(comm.size())) == comm.rank()) {
      mine.add(x[k]);
      my_lo = std::min(my_lo, x[k]);
      my_hi = std::max(my_hi, x[k]);
    }
  }
  const double s = comm.sum(mine), ref = all.value();
  ExactSum inf_part;
  if (comm.rank() == comm.size() - 1) inf_part.add(INFINITY);
  const double s_inf = comm.sum(inf_part);
  const bool ok = std::bit_cast<std::uint64_t>(s) == std::bit_cast<std::uint64_t>(ref) && comm.min(my_lo) == lo &&
                  comm.max(my_hi) == hi && s_inf == INFINITY;
  if (comm.rank() == 0)
    std::printf("mpi_reductions: %d rank(s), sum %.17g (one process: %.17g), %s (%s)\n", comm.size(), s, ref,
                ok ? "same bits" : "MISMATCH", Communicator::library().c_str());
  return ok ? 0 : 1;
}

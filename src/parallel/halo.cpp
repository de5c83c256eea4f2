#include "parallel/halo.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sloshsph {

namespace {
void check_mpi(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// Squared distance from x to the box [lo, hi] (0 inside).
double distance2(const double* x, int dim, const double* lo, const double* hi) {
  double d2 = 0;
  for (int a = 0; a < dim; ++a) {
    const double d = x[a] < lo[a] ? lo[a] - x[a] : (x[a] > hi[a] ? x[a] - hi[a] : 0.0);
    d2 += d * d;
  }
  return d2;
}
} // namespace

std::size_t HaloPlan::received() const {
  return static_cast<std::size_t>(std::accumulate(recv_count.begin(), recv_count.end(), 0L));
}

void bounding_box(const std::vector<double>& xyz, int dim, double lo[3], double hi[3]) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = a < dim ? INFINITY : -HUGE_VAL;
    hi[a] = a < dim ? -INFINITY : HUGE_VAL;
  }
  const std::size_t n = xyz.size() / static_cast<std::size_t>(dim);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) {
      lo[a] = std::min(lo[a], xyz[i * static_cast<std::size_t>(dim) + static_cast<std::size_t>(a)]);
      hi[a] = std::max(hi[a], xyz[i * static_cast<std::size_t>(dim) + static_cast<std::size_t>(a)]);
    }
}

HaloPlan plan_halo(const Communicator& comm, const double lo_mine[3], const double hi_mine[3],
                   const std::vector<double>& xyz, int dim, double width) {
  const int P = comm.size();
  const std::size_t n = xyz.size() / static_cast<std::size_t>(dim);
  // Every rank's box.
  std::array<double, 6> mine{};
  std::copy_n(lo_mine, 3, mine.data());
  std::copy_n(hi_mine, 3, mine.data() + 3);
  std::vector<double> boxes(static_cast<std::size_t>(P) * 6);
  check_mpi(MPI_Allgather(mine.data(), 6, MPI_DOUBLE, boxes.data(), 6, MPI_DOUBLE, MPI_COMM_WORLD), "Allgather");
  HaloPlan plan;
  plan.send_count.assign(static_cast<std::size_t>(P), 0);
  const double w2 = width * width;
  for (int q = 0; q < P; ++q) { // by destination, each in index order
    if (q == comm.rank()) continue;
    const double* lo = &boxes[static_cast<std::size_t>(q) * 6];
    for (std::size_t i = 0; i < n; ++i)
      if (distance2(&xyz[i * static_cast<std::size_t>(dim)], dim, lo, lo + 3) < w2) {
        plan.send_index.push_back(i);
        ++plan.send_count[static_cast<std::size_t>(q)];
      }
  }
  plan.recv_count = comm.counts_to_receive(plan.send_count);
  return plan;
}

std::vector<std::uint8_t> exchange(const Communicator& comm, const HaloPlan& plan,
                                   const std::vector<std::uint8_t>& records, std::size_t record_size) {
  std::vector<std::uint8_t> out(plan.send_index.size() * record_size);
  for (std::size_t k = 0; k < plan.send_index.size(); ++k) {
    const std::size_t i = plan.send_index[k];
    if ((i + 1) * record_size > records.size()) throw std::invalid_argument("exchange: a record per local particle");
    std::copy_n(records.begin() + static_cast<std::ptrdiff_t>(i * record_size), record_size,
                out.begin() + static_cast<std::ptrdiff_t>(k * record_size));
  }
  return comm.alltoall_records(out, record_size, plan.send_count, plan.recv_count);
}

} // namespace sloshsph

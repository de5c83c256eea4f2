#include "parallel/communicator.hpp"

#include <mpi.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace sloshsph {

namespace {
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, static_cast<std::size_t>(len)));
  }
}
} // namespace

Communicator::Communicator(int* argc, char*** argv) {
  int initialised = 0;
  check(MPI_Initialized(&initialised), "MPI_Initialized");
  if (!initialised) check(MPI_Init(argc, argv), "MPI_Init");
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

Communicator::~Communicator() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

double Communicator::sum(const ExactSum& partial) const {
  ExactSum s = partial;
  s.normalise(); // limbs below 2^32 each: the sum over 2^31 ranks cannot overflow
  std::array<std::int64_t, ExactSum::n_limbs> total{};
  check(MPI_Allreduce(s.limbs().data(), total.data(), ExactSum::n_limbs, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce (sum)");
  // The non-finite part: a nan or inf on any rank is the result, as in a plain sum.
  const double special = s.non_finite();
  double any = 0;
  check(MPI_Allreduce(&special, &any, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce (non-finite)");
  if (any != 0 || std::isnan(any)) return any;
  ExactSum r;
  r.limbs() = total;
  return r.value();
}

double Communicator::max(double x) const {
  double r = x;
  check(MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce (max)");
  return r;
}

double Communicator::min(double x) const {
  double r = x;
  check(MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce (min)");
  return r;
}

std::vector<int> Communicator::counts_to_receive(const std::vector<int>& send_count) const {
  std::vector<int> recv(static_cast<std::size_t>(size_));
  check(MPI_Alltoall(send_count.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Alltoall");
  return recv;
}

std::vector<std::uint8_t> Communicator::alltoall_records(const std::vector<std::uint8_t>& out, std::size_t record_size,
                                                         const std::vector<int>& send_count,
                                                         const std::vector<int>& recv_count) const {
  // Counts and displacements in bytes (a derived type would lift the int limit: 2^31 bytes a rank).
  const std::size_t P = static_cast<std::size_t>(size_);
  std::vector<int> sc(P), sd(P), rc(P), rd(P);
  std::size_t s_at = 0, r_at = 0;
  for (std::size_t r = 0; r < P; ++r) {
    sc[r] = static_cast<int>(static_cast<std::size_t>(send_count[r]) * record_size);
    sd[r] = static_cast<int>(s_at);
    s_at += static_cast<std::size_t>(sc[r]);
    rc[r] = static_cast<int>(static_cast<std::size_t>(recv_count[r]) * record_size);
    rd[r] = static_cast<int>(r_at);
    r_at += static_cast<std::size_t>(rc[r]);
  }
  if (s_at != out.size()) throw std::invalid_argument("alltoall_records: the counts do not match the records");
  std::vector<std::uint8_t> in(r_at);
  check(MPI_Alltoallv(out.data(), sc.data(), sd.data(), MPI_BYTE, in.data(), rc.data(), rd.data(), MPI_BYTE,
                      MPI_COMM_WORLD),
        "MPI_Alltoallv");
  return in;
}

std::string Communicator::library() {
  char v[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(v, &len);
  std::string s(v, static_cast<std::size_t>(len));
  if (const auto nl = s.find_first_of("\r\n,"); nl != std::string::npos) s.resize(nl);
  return s;
}

} // namespace sloshsph

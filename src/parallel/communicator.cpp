#include "parallel/communicator.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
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
  double r = 0;
  sum(&partial, &r, 1);
  return r;
}

void Communicator::sum(const ExactSum* partial, double* out, std::size_t n) const {
  // Per sum: its limbs (below 2^32 each once normalised: the sum over 2^31 ranks cannot overflow),
  // then how many ranks hold a nan, a +inf, a -inf in it, so that the result is what a plain sum
  // of everything would give.
  constexpr std::size_t L = ExactSum::n_limbs, stride = L + 3;
  std::vector<std::int64_t> buf(n * stride, 0), total(n * stride, 0);
  for (std::size_t k = 0; k < n; ++k) {
    ExactSum s = partial[k];
    s.normalise();
    std::copy(s.limbs().begin(), s.limbs().end(), buf.begin() + std::ptrdiff_t(k * stride));
    const double special = s.non_finite();
    buf[k * stride + L] = std::isnan(special) ? 1 : 0;
    buf[k * stride + L + 1] = special == INFINITY ? 1 : 0;
    buf[k * stride + L + 2] = special == -INFINITY ? 1 : 0;
  }
  check(MPI_Allreduce(buf.data(), total.data(), static_cast<int>(buf.size()), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce (sum)");
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t* t = &total[k * stride];
    if (t[L] > 0 || (t[L + 1] > 0 && t[L + 2] > 0)) out[k] = NAN;
    else if (t[L + 1] > 0) out[k] = INFINITY;
    else if (t[L + 2] > 0) out[k] = -INFINITY;
    else {
      ExactSum r;
      std::copy(t, t + L, r.limbs().begin());
      out[k] = r.value();
    }
  }
}

void Communicator::max(double* x, std::size_t n) const {
  check(MPI_Allreduce(MPI_IN_PLACE, x, static_cast<int>(n), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD),
        "MPI_Allreduce (max)");
}

void Communicator::sum_counts(double* x, std::size_t n) const {
  check(MPI_Allreduce(MPI_IN_PLACE, x, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce (sum of counts)");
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
  // Point to point with the ranks that send or receive anything (a halo has a few neighbour ranks
  // among thousands): an MPI_Alltoallv would cost every rank a latency of the order of the rank
  // count at every exchange (docs/performance.md, the model). Arrivals are placed by source rank,
  // so the result is ordered as before, whatever the order in which messages arrive.
  const std::size_t P = static_cast<std::size_t>(size_);
  std::vector<std::size_t> sd(P + 1, 0), rd(P + 1, 0);
  for (std::size_t r = 0; r < P; ++r) {
    sd[r + 1] = sd[r] + static_cast<std::size_t>(send_count[r]) * record_size;
    rd[r + 1] = rd[r] + static_cast<std::size_t>(recv_count[r]) * record_size;
  }
  if (sd[P] != out.size()) throw std::invalid_argument("alltoall_records: the counts do not match the records");
  std::vector<std::uint8_t> in(rd[P]);
  std::vector<MPI_Request> requests;
  constexpr int tag = 53;
  const auto me = static_cast<std::size_t>(rank_);
  // Posts a receive (send) of rank r's slice [at[r], at[r + 1]) of buf, if any.
  const auto post = [&](bool send, std::uint8_t* buf, const std::vector<std::size_t>& at, std::size_t r) {
    const std::size_t bytes = at[r + 1] - at[r];
    if (bytes == 0 || r == me) return;
    if (bytes > std::size_t{INT32_MAX}) throw std::runtime_error("alltoall_records: more than 2^31 bytes with a rank");
    requests.emplace_back();
    const int peer = static_cast<int>(r), n = static_cast<int>(bytes);
    check(send ? MPI_Isend(buf + at[r], n, MPI_BYTE, peer, tag, MPI_COMM_WORLD, &requests.back())
               : MPI_Irecv(buf + at[r], n, MPI_BYTE, peer, tag, MPI_COMM_WORLD, &requests.back()),
          send ? "MPI_Isend" : "MPI_Irecv");
  };
  for (std::size_t r = 0; r < P; ++r) post(false, in.data(), rd, r);
  // MPI_Isend only reads it (its buffer is const void*); one lambda serves both directions.
  for (std::size_t r = 0; r < P; ++r) post(true, const_cast<std::uint8_t*>(out.data()), sd, r);
  if (sd[me + 1] != sd[me] || rd[me + 1] != rd[me]) { // to itself (a migration keeps most records)
    if (sd[me + 1] - sd[me] != rd[me + 1] - rd[me]) throw std::invalid_argument("alltoall_records: own counts differ");
    std::copy(out.begin() + std::ptrdiff_t(sd[me]), out.begin() + std::ptrdiff_t(sd[me + 1]),
              in.begin() + std::ptrdiff_t(rd[me]));
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  return in;
}

FileGroup Communicator::file_group() const { return {static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD)), rank_, size_}; }

void Communicator::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code); // not reached
}

bool Communicator::launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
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

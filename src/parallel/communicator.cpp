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

std::string Communicator::library() {
  char v[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(v, &len);
  std::string s(v, static_cast<std::size_t>(len));
  if (const auto nl = s.find_first_of("\r\n,"); nl != std::string::npos) s.resize(nl);
  return s;
}

} // namespace sloshsph

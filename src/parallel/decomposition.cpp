#include "parallel/decomposition.hpp"

#include <mpi.h>
#include <zoltan.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sloshsph {

namespace {
void check_zoltan(int rc, const char* what) {
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN) throw std::runtime_error(std::string("Zoltan: ") + what + " failed");
}
void check_mpi(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
} // namespace

// Zoltan asks for the points through these (C callbacks, data = the Decomposition).
struct DecompositionCallbacks {
  static int count(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<int>(static_cast<Decomposition*>(data)->weight_->size());
  }
  static void list(void* data, int, int, ZOLTAN_ID_PTR global, ZOLTAN_ID_PTR local, int wdim, float* w, int* ierr) {
    const auto& d = *static_cast<Decomposition*>(data);
    const std::size_t n = d.weight_->size();
    for (std::size_t i = 0; i < n; ++i) {
      global[i] = static_cast<ZOLTAN_ID_TYPE>(d.gid_offset_ + i); // unique over the ranks
      local[i] = static_cast<ZOLTAN_ID_TYPE>(i);
      if (wdim > 0) w[i] = static_cast<float>((*d.weight_)[i]);
    }
    *ierr = ZOLTAN_OK;
  }
  static int dims(void* data, int* ierr) {
    *ierr = ZOLTAN_OK;
    return static_cast<Decomposition*>(data)->dim_;
  }
  static void coords(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR local, int dim, double* x, int* ierr) {
    const auto& d = *static_cast<Decomposition*>(data);
    for (int k = 0; k < n; ++k)
      for (int a = 0; a < dim; ++a)
        x[k * dim + a] =
            (*d.xyz_)[static_cast<std::size_t>(local[k]) * static_cast<std::size_t>(dim) + static_cast<std::size_t>(a)];
    *ierr = ZOLTAN_OK;
  }
};

Decomposition::Decomposition(const Communicator& comm, int dim) : comm_(comm), dim_(dim) {
  float version = 0;
  check_zoltan(Zoltan_Initialize(0, nullptr, &version), "initialise");
  zz_ = Zoltan_Create(MPI_COMM_WORLD);
  if (!zz_) throw std::runtime_error("Zoltan: create failed");
  Zoltan_Set_Param(zz_, "DEBUG_LEVEL", "0");
  Zoltan_Set_Param(zz_, "LB_METHOD", "RCB");
  Zoltan_Set_Param(zz_, "NUM_GID_ENTRIES", "1");
  Zoltan_Set_Param(zz_, "NUM_LID_ENTRIES", "1");
  Zoltan_Set_Param(zz_, "OBJ_WEIGHT_DIM", "1");
  Zoltan_Set_Param(zz_, "RETURN_LISTS", "PARTS");
  Zoltan_Set_Param(zz_, "KEEP_CUTS", "1"); // for owner()
  Zoltan_Set_Param(zz_, "RCB_REUSE", "1"); // cuts near the last ones: less migration
  Zoltan_Set_Num_Obj_Fn(zz_, DecompositionCallbacks::count, this);
  Zoltan_Set_Obj_List_Fn(zz_, DecompositionCallbacks::list, this);
  Zoltan_Set_Num_Geom_Fn(zz_, DecompositionCallbacks::dims, this);
  Zoltan_Set_Geom_Multi_Fn(zz_, DecompositionCallbacks::coords, this);
}

Decomposition::~Decomposition() { Zoltan_Destroy(&zz_); }

std::vector<int> Decomposition::partition(const std::vector<double>& xyz, const std::vector<double>& weight) {
  if (xyz.size() != weight.size() * static_cast<std::size_t>(dim_))
    throw std::invalid_argument("Decomposition::partition: xyz must hold dim coordinates per weight");
  xyz_ = &xyz;
  weight_ = &weight;
  unsigned long long n = weight.size(), before = 0;
  check_mpi(MPI_Exscan(&n, &before, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "Exscan");
  gid_offset_ = comm_.rank() == 0 ? 0 : static_cast<std::size_t>(before);
  int changes = 0, n_gid = 0, n_lid = 0, n_import = 0, n_export = 0;
  ZOLTAN_ID_PTR imp_g = nullptr, imp_l = nullptr, exp_g = nullptr, exp_l = nullptr;
  int *imp_p = nullptr, *imp_part = nullptr, *exp_p = nullptr, *exp_part = nullptr;
  const int rc = Zoltan_LB_Partition(zz_, &changes, &n_gid, &n_lid, &n_import, &imp_g, &imp_l, &imp_p, &imp_part,
                                     &n_export, &exp_g, &exp_l, &exp_p, &exp_part);
  std::vector<int> dest(weight.size(), comm_.rank());
  if (rc == ZOLTAN_OK || rc == ZOLTAN_WARN)
    for (int k = 0; k < n_export; ++k) dest[exp_l[k]] = exp_part[k];
  Zoltan_LB_Free_Part(&imp_g, &imp_l, &imp_p, &imp_part);
  Zoltan_LB_Free_Part(&exp_g, &exp_l, &exp_p, &exp_part);
  xyz_ = weight_ = nullptr;
  check_zoltan(rc, "partition");
  return dest;
}

int Decomposition::owner(const double* x) const {
  if (comm_.size() == 1) return 0;
  double p[3] = {0, 0, 0};
  std::copy(x, x + dim_, p);
  int proc = -1, part = -1;
  check_zoltan(Zoltan_LB_Point_PP_Assign(zz_, p, &proc, &part), "point assign");
  return part;
}

void Decomposition::box(double lo[3], double hi[3]) const {
  if (comm_.size() == 1) { // no cut: everything
    std::fill(lo, lo + 3, -HUGE_VAL);
    std::fill(hi, hi + 3, HUGE_VAL);
    return;
  }
  int ndim = 0;
  check_zoltan(Zoltan_RCB_Box(zz_, comm_.rank(), &ndim, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]), "RCB box");
}

double Decomposition::imbalance(const std::vector<double>& weight) const {
  ExactSum mine;
  double local = 0;
  for (double w : weight) {
    mine.add(w);
    local += w;
  }
  const double total = comm_.sum(mine), largest = comm_.max(local);
  return total > 0 ? largest * comm_.size() / total : 1.0;
}

std::vector<std::uint8_t> migrate(const Communicator& comm, const std::vector<std::uint8_t>& data,
                                  std::size_t record_size, const std::vector<int>& dest) {
  const int P = comm.size();
  if (data.size() != dest.size() * record_size) throw std::invalid_argument("migrate: one destination per record");
  // Records grouped by destination, each group in its original order (a stable counting sort).
  std::vector<int> send_count(static_cast<std::size_t>(P), 0);
  for (int d : dest) {
    if (d < 0 || d >= P) throw std::invalid_argument("migrate: destination rank out of range");
    ++send_count[static_cast<std::size_t>(d)];
  }
  std::vector<int> send_at(static_cast<std::size_t>(P) + 1, 0);
  std::partial_sum(send_count.begin(), send_count.end(), send_at.begin() + 1);
  std::vector<std::uint8_t> out(data.size());
  std::vector<int> fill(send_at.begin(), send_at.end() - 1);
  for (std::size_t i = 0; i < dest.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(fill[static_cast<std::size_t>(dest[i])]++);
    std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(i * record_size), record_size,
                out.begin() + static_cast<std::ptrdiff_t>(at * record_size));
  }
  return comm.alltoall_records(out, record_size, send_count, comm.counts_to_receive(send_count));
}

} // namespace sloshsph

#pragma once
// What a run will cost, from the case alone (sloshsph info): particle counts, memory, the step
// size at t = 0, steps and wall time at the benchmark's throughput, and the output volume.
#include "core/config.hpp"

#include <cstddef>
#include <string>

namespace sloshsph {

struct RunEstimate {
  // From the lattice formula (run/fill_count.hpp), never by building the particles; double, so
  // that no resolution wraps around. counts_exact: false where the count is approximate,
  // counts_about says why (FillCount::about).
  double n_fluid = 0, n_ghost = 0;
  bool counts_exact = true;
  std::string counts_about;
  double memory_bytes = 0;         // peak resident memory of the run, estimated
  double machine_memory = 0;       // bytes available on this machine (MemAvailable), 0 if unknown
  double dt0 = 0;                  // s, step size at t = 0 (the liquid at rest: acoustic bound)
  std::string dt0_bound = "sound"; // which bound of (10) gives it
  double steps_min = 0;            // end_time / dt0: a lower bound (impacts shrink dt)
  // The diffusion bound dt_d (scheme.cfl_diffusion) with delta_ij and mu^T_ij at their caps after
  // eq. (8), on the initial lattice: the step of a violent phase (in the paper's 3D oil case,
  // from the first steps on: no-slip shear at the wall edges). steps_max = end_time / min(dt0, it).
  double dt_capped = 0;
  double steps_max = 0;
  double throughput = 0; // particle-steps per second per core assumed
  int threads = 1;
  double wall_s_min = 0; // s, at that throughput
  double wall_s_max = 0; // s, the same for steps_max
  long snapshots = 0;
  double snapshot_bytes = 0, timeseries_bytes = 0;
  // The tank's peak acceleration from the motion law's parameters (m/s^2; 0 for a table, unknown
  // before it is read) and the density change it gives the liquid at rest, (g + a) H / c0^2.
  double peak_tank_acceleration = 0;
  double compression = 0;
};

// The communication model of docs/performance.md ("A model of the communication"): the wall
// seconds of one step of n particles split over `ranks` ranks of one thread, computation at
// `throughput` plus the halo exchanges (today an all-ranks MPI_Alltoallv each) and the global
// reductions, on an assumed network (5 GB/s per rank, 2 log2(P) us a reduction).
double step_seconds_on_ranks(double n, double ranks, int dim, double throughput);
// The fewest ranks (one thread each) that do `particle_steps / n` steps of n particles within
// `wall_s`; 0 when no rank count does (then `best` gets the shortest wall time the model gives,
// and `at` its rank count).
double ranks_for_wall(double n, double steps, double wall_s, int dim, double throughput, double* best = nullptr,
                      double* at = nullptr);
// "36h", "2d", "90min", "600s" or a bare number of hours, in seconds; throws std::invalid_argument.
double parse_wall(const std::string& text);

// What makes a run absurd (issue 56, item 10): refused by `run` unless --force, said by `info`.
inline constexpr double absurd_steps = 1e9;            // steps at the t = 0 bound (the paper's runs: < 2e6)
inline constexpr double absurd_wall_s = 365 * 86400.0; // a year at the sound bound on the run's threads
inline constexpr double absurd_compression =
    1.0; // the density doubled: 100 times what a weakly compressible run allows

// The known defects of the wall models beyond the mirror ghosts, one line said by `info` and at the
// start of `run` before the run is paid for: the dummy walls under a lateral or turning motion
// (docs/notes/tank_shapes.md), the moving images at a curved wall (docs/notes/wall_models.md);
// "" otherwise.
std::string wall_model_note(const Config& cfg);
// Why the run is absurd, with its numbers; empty when it is not.
std::string absurd_cost(const RunEstimate& e, const Config& cfg);

template <int Dim> RunEstimate estimate_run(const Config& cfg, int threads);

// A few lines for the terminal; with wall_s > 0 (info --wall) also the ranks it takes.
std::string describe(const RunEstimate& e, const Config& cfg, double wall_s = 0);

} // namespace sloshsph

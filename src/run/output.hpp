#pragma once
// The run's observers: time series (CSV), particle snapshots (HDF5 + XDMF), the effective
// parameters, the summary and the progress line. Reads Observations only; never the scheme.
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"
#include "run/simulation.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace sloshsph {

// The time-series columns, in order (documented in docs/outputs.md).
std::vector<Column> timeseries_columns();

template <int Dim> class RunOutput {
 public:
  // Creates the output folder (error if not writable), writes the parameters files. With
  // `restart`, continues the files of the interrupted run: time-series rows from the checkpoint's
  // step on are dropped (the restarted run writes them again), the snapshot series is extended.
  RunOutput(const Simulation<Dim>& sim, std::FILE* progress = stderr, const CheckpointData* restart = nullptr);
  // The output counters, for a checkpoint.
  void save(CheckpointData& data) const;
  // Makes every row written so far durable (before a checkpoint).
  void flush() { series_.flush(); }
  void observe(const Observation<Dim>& obs);
  // Writes a snapshot of the current state now (used for the final state and on failure).
  void snapshot(const Observation<Dim>& obs);
  // summary.md + summary.toml at the end of the run.
  void finish(const Observation<Dim>& last, const std::string& status);
  const std::string& directory() const { return dir_; }

 private:
  // case.toml (the effective case) and derived.toml (the quantities derived at t = 0).
  void write_parameters() const;
  void progress_line(const Observation<Dim>& obs, bool final);

  const Simulation<Dim>& sim_;
  std::string dir_;
  TimeSeriesWriter series_;
  SnapshotWriter snapshots_;
  std::FILE* progress_;
  double next_series_ = 0, next_snapshot_ = 0;
  int snapshot_index_ = 0;
  std::chrono::steady_clock::time_point start_, last_progress_;
  // A restarted run: the wall time of the earlier processes (from the checkpoint), and where this
  // one started, so that the summary's wall time is the run's and the rates and ETA this process's.
  double wall_before_ = 0, t_start_ = 0;
  long step_start_ = 0;
  double worst_closure_ = 0, worst_volume_ = 0, min_wc_ratio_ = INFINITY;
  double worst_closure_system_ = 0;  // spring_mass: largest |closure_system_rel|
  bool wc_warned_ = false;
  long last_snapshot_step_ = -1;
};

extern template class RunOutput<2>;
extern template class RunOutput<3>;

} // namespace sloshsph

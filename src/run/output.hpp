#pragma once
// The run's observers: time series (CSV), particle snapshots (HDF5 + XDMF), the effective
// parameters, the summary and the progress line. Reads Observations only; never the scheme.
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"
#include "run/progress.hpp"
#include "run/simulation.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sloshsph {

// What a time-series row is made of (the state at t after the first-stage evaluation).
struct SeriesRow {
  double t;
  long step;
  const StepSize& st;
  double max_stiffness; // max_i sum_j F V (2 delta + K nu_eff) of the step's first stage
  const TankState& tank;
  const BudgetRow& b;
  const PowerArray& pw;
  double n_free_surface, n_ghosts, dE;
  double lambda_interior; // Simulation::lambda_interior at the step's first stage (dummy walls)
};
// A time-series column: adding one is one entry of series_table() (and its row in docs/outputs.md).
struct SeriesColumn {
  const char* name;
  const char* unit;
  const char* description;
  double (*value)(const SeriesRow&);
  // Written only by a run whose tank translates or turns (Lateral), turns (Turning), or has walls
  // other than the mirror ghosts (Dummy: dummy particles or moving images): the series of every other run keeps its columns, so that a run of an earlier
  // version continues (restart appends).
  enum Written { Always, Lateral, Turning, Dummy } written = Always;
};
const std::vector<SeriesColumn>& series_table();
// Every time-series column, in order (documented in docs/outputs.md).
std::vector<Column> timeseries_columns();
// The columns a run of `cfg` writes.
std::vector<const SeriesColumn*> series_columns(const Config& cfg);

// Every entry a run writes in its output folder: what makes a folder another run's, and what
// `run --overwrite` removes (a driver's files, such as run.log or validate.key, stay).
const std::vector<std::string>& run_results();
// The columns of parallel.csv, the split of a run on several ranks (docs/outputs.md).
std::vector<Column> parallel_columns();
// The text of a run's case.toml: the effective case, which `sloshsph run` reads as is.
std::string case_file_text(const Config& cfg);

// Progress lines: on a terminal one line rewritten ('\r') every output.progress_interval; into
// a file or a pipe (a log) whole lines, every log_progress_interval or progress_interval if longer.
constexpr double log_progress_interval = 30.0; // s of wall time
// The ETA is the remaining simulated time at the rate of the last eta_window of wall time.
constexpr double eta_window = 30.0; // s

template <int Dim> class RunOutput {
 public:
  // Creates the output folder (error if not writable), writes the parameters files. With
  // `restart`, continues the files of the interrupted run: time-series rows from the checkpoint's
  // step on are dropped (the restarted run writes them again), the snapshot series is extended.
  RunOutput(const Simulation<Dim>& sim, std::FILE* progress = stderr, const CheckpointData* restart = nullptr);
  // The output counters, for a checkpoint.
  void save(CheckpointData& data) const;
  // Makes every row written so far durable (before a checkpoint).
  void flush() {
    if (series_) series_->flush();
    if (split_) split_->flush();
  }
  // Several ranks: every rank observes every step (the snapshots gather the particles of all, a
  // collective), rank 0 alone writes the files and the progress.
  void observe(const Observation<Dim>& obs);
  // Writes a snapshot of the current state now (used for the final state and on failure). Collective.
  void snapshot(const Observation<Dim>& obs);
  // summary.md at the end of the run (its last progress line first).
  void finish(const Observation<Dim>& last, const std::string& status);
  // Ends the progress: the last observed state on a whole line, unless it is already there. Before
  // any message that follows the progress (warnings, errors, the end of the run).
  void end_progress();
  const std::string& directory() const { return dir_; }

 private:
  // case.toml (the effective case) and derived.toml (the quantities derived at t = 0).
  void write_parameters(const StepSize& st) const;
  void progress_line(bool final);

  const Simulation<Dim>& sim_;
  std::string dir_;
  bool writer_;                              // rank 0: the one that writes files
  std::vector<const SeriesColumn*> columns_; // of the time series: series_columns(the case)
  std::optional<TimeSeriesWriter> series_;   // rank 0 only
  std::optional<SnapshotWriter> snapshots_;
  std::optional<TimeSeriesWriter> split_; // parallel.csv, several ranks only
  double worst_imbalance_ = 1;
  std::FILE* progress_;
  bool terminal_ = false;  // progress_ is a terminal: '\r' lines
  bool line_open_ = false; // a '\r' line without its '\n' is on the terminal
  // The last observed state, for the progress line.
  struct Shown {
    double t = 0, dt = 0;
    long step = -1;
    DtBound bound = DtBound::Sound;
    std::size_t n_owned = 0, n_ghost = 0;
  } now_;
  long printed_step_ = -1; // the step of the last progress line
  RecentRate rate_{eta_window};
  double next_series_ = 0, next_snapshot_ = 0;
  int snapshot_index_ = 0;
  std::chrono::steady_clock::time_point start_, last_progress_;
  // A restarted run: the wall time of the earlier processes (from the checkpoint), and where this
  // one started, so that the summary's wall time is the run's and its rate this process's.
  double wall_before_ = 0;
  long step_start_ = 0;
  double worst_closure_ = 0, worst_volume_ = 0, min_wc_ratio_ = INFINITY;
  double worst_closure_system_ = 0; // spring_mass: largest |closure_system_rel|
  bool wc_warned_ = false;
  bool lambda_warned_ = false; // the interior lambda has fallen below lambda_interior_warn
  // Below this median interior lambda the particles no longer fill the liquid: a swollen cloud
  // (0.87 at the end of the sway of docs/notes/tank_shapes.md, 0.997 with mirror ghosts). A
  // fragmented liquid lowers it too, not as far (the paper's 2D case at N = 22: 0.95 at 2.5 T with
  // either wall model, 0.935 at the lowest with the dummy walls).
  static constexpr double lambda_interior_warn = 0.9;
  long last_snapshot_step_ = -1;
};

extern template class RunOutput<2>;
extern template class RunOutput<3>;

} // namespace sloshsph

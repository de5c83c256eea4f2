#include "run/output.hpp"

#include "scheme/isa.hpp"

#include <omp.h>

#include "io/atomic_file.hpp"
#include "io/case_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace sloshsph {

namespace fs = std::filesystem;

// Each time-series column, written once: its name, unit and meaning (docs/outputs.md is checked
// against them) and the value it takes from a row's inputs.
const std::vector<SeriesColumn>& series_table() {
  static const std::vector<SeriesColumn> table = {
      {"time", "s", "simulated time t", [](const SeriesRow& r) { return r.t; }},
      {"step", "", "completed time steps", [](const SeriesRow& r) { return double(r.step); }},
      {"dt", "s", "step size taken from t (eq. 10)", [](const SeriesRow& r) { return r.st.dt; }},
      {"dt_bound", "",
       "active bound of dt: 0 viscous, 1 acceleration, 2 sound, 3 dt_max, 4 end time, 5 diffusion, 6 release of a spring-mounted tank",
       [](const SeriesRow& r) { return double(static_cast<int>(r.st.bound)); }},
      {"dt_v", "s", "viscous bound 0.031 min l^2 rho/(mu + mu^T) (eq. 10)",
       [](const SeriesRow& r) { return r.st.dt_v; }},
      {"dt_a", "s", "acceleration bound 0.3 min sqrt(dr/|a|) (eq. 10)", [](const SeriesRow& r) { return r.st.dt_a; }},
      {"dt_c", "s", "acoustic bound 0.6 l/c0 (eq. 10)", [](const SeriesRow& r) { return r.st.dt_c; }},
      {"dt_d", "s",
       "diffusion-stability bound cfl_diffusion / max sum F V (2 delta + K nu_eff) (not in the paper; inf when off)",
       [](const SeriesRow& r) { return r.st.dt_d; }},
      {"dt_lambda_d", "",
       "dt max_i sum_j F V (2 delta + K nu_eff): the step's largest dt lambda of the diffusive terms (6), (8)",
       [](const SeriesRow& r) { return r.st.dt * r.max_stiffness; }},
      {"z_tank", "m", "tank displacement from its initial position, up positive",
       [](const SeriesRow& r) { return r.tank.z; }},
      {"v_tank", "m/s", "tank velocity", [](const SeriesRow& r) { return r.tank.v; }},
      {"a_tank", "m/s^2", "tank acceleration; g_eff = -(g + a_tank) e_z", [](const SeriesRow& r) { return r.tank.a; }},
      {"x_tank", "m", "tank displacement along x (motion_x; a translating tank only)",
       [](const SeriesRow& r) { return r.tank.lateral[0].d; }, SeriesColumn::Lateral},
      {"v_x_tank", "m/s", "tank velocity along x", [](const SeriesRow& r) { return r.tank.lateral[0].v; },
       SeriesColumn::Lateral},
      {"a_x_tank", "m/s^2", "tank acceleration along x; g_eff = -g e_z - (a_x_tank, a_y_tank, a_tank)",
       [](const SeriesRow& r) { return r.tank.lateral[0].a; }, SeriesColumn::Lateral},
      {"y_tank", "m", "tank displacement along y (motion_y, 3D)",
       [](const SeriesRow& r) { return r.tank.lateral[1].d; }, SeriesColumn::Lateral},
      {"v_y_tank", "m/s", "tank velocity along y", [](const SeriesRow& r) { return r.tank.lateral[1].v; },
       SeriesColumn::Lateral},
      {"a_y_tank", "m/s^2", "tank acceleration along y", [](const SeriesRow& r) { return r.tank.lateral[1].a; },
       SeriesColumn::Lateral},
      {"roll", "deg", "tank angle about x (motion_roll; a turning tank only: Q = R_z(yaw) R_y(pitch) R_x(roll))",
       [](const SeriesRow& r) { return r.tank.rotation[0].d * 180 / std::numbers::pi; }, SeriesColumn::Turning},
      {"pitch", "deg", "tank angle about y",
       [](const SeriesRow& r) { return r.tank.rotation[1].d * 180 / std::numbers::pi; }, SeriesColumn::Turning},
      {"yaw", "deg", "tank angle about z",
       [](const SeriesRow& r) { return r.tank.rotation[2].d * 180 / std::numbers::pi; }, SeriesColumn::Turning},
      {"E_K", "J", "kinetic energy in the tank frame, sum m |u|^2 / 2 (per m of width in 2D)",
       [](const SeriesRow& r) { return r.b.E_K; }},
      {"E_P", "J", "potential energy sum m g z, z from the tank bottom", [](const SeriesRow& r) { return r.b.E_P; }},
      {"E_C", "J", "elastic energy (eq. 12), zero at rho = rho0", [](const SeriesRow& r) { return r.b.E_C; }},
      {"E_total", "J", "E_K + E_P + E_C", [](const SeriesRow& r) { return r.b.E_total; }},
      {"volume", "m^3", "total volume sum m/rho (m^2 in 2D)", [](const SeriesRow& r) { return r.b.volume; }},
      {"volume_error", "", "volume / volume(t=0) - 1", [](const SeriesRow& r) { return r.b.volume_error; }},
      {"max_speed", "m/s", "max |u|", [](const SeriesRow& r) { return r.b.max_speed; }},
      {"max_p", "Pa", "max pressure", [](const SeriesRow& r) { return r.b.max_p; }},
      {"min_p", "Pa", "min pressure", [](const SeriesRow& r) { return r.b.min_p; }},
      {"n_free_surface", "", "particles flagged as free surface", [](const SeriesRow& r) { return r.n_free_surface; }},
      {"n_ghosts", "", "wall ghost particles that can interact: the images of the particles within l of a wall",
       [](const SeriesRow& r) { return r.n_ghosts; }},
      {"P_inviscid_fluid", "W", "pressure/compression power of fluid-fluid pairs (round-off zero: a check)",
       [](const SeriesRow& r) { return r.pw[P_inviscid_fluid]; }},
      {"P_wall_pressure", "W", "pressure/compression power of fluid-ghost pairs (work of the walls)",
       [](const SeriesRow& r) { return r.pw[P_wall_pressure]; }},
      {"P_V", "W", "resolved viscous power, mu part of eq. (13), <= 0, wall friction included",
       [](const SeriesRow& r) { return r.pw[P_viscous]; }},
      {"P_V_turb", "W", "sub-grid power, mu^T part of eq. (13), <= 0, wall friction included",
       [](const SeriesRow& r) { return r.pw[P_turbulent]; }},
      {"P_V_wall", "W", "fluid-ghost part of P_V + P_V_turb (no-slip wall friction)",
       [](const SeriesRow& r) { return r.pw[P_viscous_wall]; }},
      {"P_delta", "W", "density diffusion power (eq. 14)", [](const SeriesRow& r) { return r.pw[P_diffusion]; }},
      {"P_shift", "W", "P(du): ALE terms of (5) and potential energy moved by du",
       [](const SeriesRow& r) { return r.pw[P_shifting]; }},
      {"P_shift_mass", "W", "ALE-continuity part of P_shift (included in it)",
       [](const SeriesRow& r) { return r.pw[P_shift_mass]; }},
      {"P_shift_pot", "W", "potential-energy part sum m g dw of P_shift (included in it)",
       [](const SeriesRow& r) { return r.pw[P_shift_potential]; }},
      {"P_NI", "W", "power of the non-inertial force, -a_tank sum m w (-A . sum m u for a translating tank)",
       [](const SeriesRow& r) { return r.pw[P_non_inertial]; }},
      {"E_D_V", "J", "dissipated by resolved viscosity, -integral P_V dt (eq. 15), >= 0",
       [](const SeriesRow& r) { return r.b.E_D_viscous; }},
      {"E_D_turb", "J", "dissipated by the sub-grid model, -integral P_V_turb dt",
       [](const SeriesRow& r) { return r.b.E_D_turbulent; }},
      {"E_D_delta", "J", "dissipated by density diffusion, -integral P_delta dt",
       [](const SeriesRow& r) { return r.b.E_D_diffusion; }},
      {"E_D_shift", "J", "dissipated by shifting, -integral P_shift dt",
       [](const SeriesRow& r) { return r.b.E_D_shifting; }},
      {"E_D", "J", "total dissipated energy E_diss (eq. 15), sum of the four above",
       [](const SeriesRow& r) { return r.b.E_D_total; }},
      {"E_D_norm", "", "E_D / dE with dE = rho0 g L W H 2A", [](const SeriesRow& r) { return r.b.E_D_total / r.dE; }},
      {"W_wall_pressure", "J", "integral of P_wall_pressure", [](const SeriesRow& r) { return r.b.W_wall_pressure; }},
      {"W_NI", "J", "integral of P_NI dt", [](const SeriesRow& r) { return r.b.W_non_inertial; }},
      {"E_wall_clip", "J", "energy change of particles put back inside the tank after crossing a wall",
       [](const SeriesRow& r) { return r.b.E_wall_clip; }},
      {"closure", "J", "(E_total - E_total(0)) - integral of all powers: time-integration error",
       [](const SeriesRow& r) { return r.b.closure; }},
      {"closure_rel", "", "closure / dE", [](const SeriesRow& r) { return r.b.closure_rel; }},
      {"F_z", "N", "vertical force of the liquid on the tank, from the fluid-ghost pairs",
       [](const SeriesRow& r) { return r.b.F_z; }},
      {"F_z_momentum", "N", "the same from the momentum balance -M (g + a_tank) - sum m dw/dt",
       [](const SeriesRow& r) { return r.b.F_z_momentum; }},
      {"F_z_dyn", "N", "F_z + M (g + a_tank) (eq. 17)", [](const SeriesRow& r) { return r.b.F_z_dyn; }},
      {"F_z_no_weight", "N", "F_z + M g: the force with the liquid weight removed",
       [](const SeriesRow& r) { return r.b.F_z_no_weight; }},
      {"F_x", "N", "force of the liquid on the tank along x, from the fluid-ghost pairs (a translating tank only)",
       [](const SeriesRow& r) { return r.b.F_x; }, SeriesColumn::Lateral},
      {"F_x_momentum", "N", "the same from the momentum balance -M a_x_tank - sum m du_x/dt",
       [](const SeriesRow& r) { return r.b.F_x_momentum; }, SeriesColumn::Lateral},
      {"F_y", "N", "force along y, from the fluid-ghost pairs", [](const SeriesRow& r) { return r.b.F_y; },
       SeriesColumn::Lateral},
      {"F_y_momentum", "N", "the same from the momentum balance", [](const SeriesRow& r) { return r.b.F_y_momentum; },
       SeriesColumn::Lateral},
      {"M_x", "N m",
       "moment of the liquid on the tank about the pivot, tank axes, from the fluid-ghost pairs (a turning tank only)",
       [](const SeriesRow& r) { return r.b.M_x; }, SeriesColumn::Turning},
      {"M_y", "N m", "the same about y (N in 2D)", [](const SeriesRow& r) { return r.b.M_y; }, SeriesColumn::Turning},
      {"M_z", "N m", "the same about z", [](const SeriesRow& r) { return r.b.M_z; }, SeriesColumn::Turning},
      {"M_x_momentum", "N m",
       "M_x from the angular-momentum balance -sum (r - r_O) x m (du/dt - f_NI): differs by the moment of the ALE "
       "momentum term's pair forces",
       [](const SeriesRow& r) { return r.b.M_x_momentum; }, SeriesColumn::Turning},
      {"M_y_momentum", "N m", "the same about y", [](const SeriesRow& r) { return r.b.M_y_momentum; },
       SeriesColumn::Turning},
      {"M_z_momentum", "N m", "the same about z", [](const SeriesRow& r) { return r.b.M_z_momentum; },
       SeriesColumn::Turning},
      {"P_grav_turn", "W", "-sum m (dg_t/dt) . r: the change of E_P as gravity turns in tank axes (in the closure)",
       [](const SeriesRow& r) { return r.pw[P_gravity_turn]; }, SeriesColumn::Turning},
      {"W_grav_turn", "J", "integral of P_grav_turn dt", [](const SeriesRow& r) { return r.b.W_gravity_turn; },
       SeriesColumn::Turning},
      {"W_ext", "J", "-integral F_z v_tank dt (eq. 16); -integral F . V dt for a translating tank",
       [](const SeriesRow& r) { return r.b.W_ext; }},
      {"W_ext_dyn", "J", "-integral F_z^dyn v_tank dt (eq. 18); along x and y F^dyn = F + M a",
       [](const SeriesRow& r) { return r.b.W_ext_dyn; }},
      {"E_M_stat", "J", "M (|V|^2/2 + g z_tank) (eq. 18), V the tank's velocity",
       [](const SeriesRow& r) { return r.b.E_M_stat; }},
      {"wc_ratio", "", "c0 / max(max_speed, sqrt((max_p - min_p)/rho0)); eq. (4) wants >= 10",
       [](const SeriesRow& r) { return r.b.wc_ratio; }},
      // The tank on springs (motion.law = "spring_mass"); zero for a prescribed motion.
      {"E_K_tank", "J", "kinetic energy of the tank structure M_s v_tank^2 / 2 (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_K_tank; }},
      {"E_spring", "J",
       "spring and gravity energy of the moving mass about the equilibrium, k (z_tank - A_r)^2 / 2 (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_spring; }},
      {"E_K_frame", "J", "liquid kinetic energy of the frame motion, v_tank sum m w + M v_tank^2 / 2 (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_K_frame; }},
      {"E_D_struct_V", "J", "dissipated by the structural viscous damping, integral c v_tank^2 dt (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_D_struct_viscous; }},
      {"E_D_struct_C", "J", "dissipated by the Coulomb friction, integral F_c |v_tank| dt + stick losses (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_D_struct_coulomb; }},
      {"E_D_struct", "J", "E_D_struct_V + E_D_struct_C (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_D_struct; }},
      {"E_system", "J",
       "tank + spring + liquid energy in the inertial frame, E_total + E_K_frame + E_K_tank + E_spring (spring_mass)",
       [](const SeriesRow& r) { return r.b.E_system; }},
      {"closure_system", "J",
       "(E_system - E_system(0)) + E_D_struct - integral of the liquid's powers but P_NI - clip terms: time-integration error (spring_mass)",
       [](const SeriesRow& r) { return r.b.closure_system; }},
      {"closure_system_rel", "", "closure_system / dE (spring_mass)",
       [](const SeriesRow& r) { return r.b.closure_system_rel; }},
      {"lambda_interior", "",
       "median lambda (eq. 7) of the particles not flagged free surface: about 1 while they fill the liquid's volume "
       "(dummy walls and moving images)",
       [](const SeriesRow& r) { return r.lambda_interior; }, SeriesColumn::Dummy},
  };
  return table;
}

std::vector<Column> timeseries_columns() {
  std::vector<Column> c;
  for (const SeriesColumn& s : series_table()) c.push_back({s.name, s.unit, s.description});
  return c;
}

std::vector<const SeriesColumn*> series_columns(const Config& cfg) {
  const bool turning = cfg.motion.rotates(), moving = turning || cfg.motion.translates();
  const bool dummy = cfg.wall_model != WallModelKind::Mirror; // dummy walls or moving images
  std::vector<const SeriesColumn*> c;
  for (const SeriesColumn& s : series_table())
    if (s.written == SeriesColumn::Always || (s.written == SeriesColumn::Lateral && moving) ||
        (s.written == SeriesColumn::Turning && turning) || (s.written == SeriesColumn::Dummy && dummy))
      c.push_back(&s);
  return c;
}

const std::vector<std::string>& run_results() {
  static const std::vector<std::string> names = {
      "timeseries.csv", "timeseries.columns.md", "summary.md",   "summary.json",       "case.toml", "derived.toml",
      "snapshots",      "checkpoints",           "parallel.csv", "parallel.columns.md"};
  return names;
}

std::vector<Column> parallel_columns() {
  return {{"time", "s", "simulated time t (the rows of timeseries.csv)"},
          {"step", "", "completed time steps"},
          {"ranks", "", "MPI ranks of the run"},
          {"imbalance", "",
           "load imbalance measured at the last sort (every 25 steps), before any rebalance: the largest rank's "
           "work (1 + row length per particle) over the mean; above --rebalance-above the sort rebalanced"},
          {"halo_particles", "", "fluid particles copied from other ranks, all ranks, at this step's first stage"},
          {"rebalance_seconds", "s", "wall time of all rebalances so far on rank 0 (RCB and migration)"},
          {"rebalances", "", "rebalances so far (in this process's part of the run)"}};
}

std::string case_file_text(const Config& cfg) {
  return "# Effective case of this run (defaults and overrides applied); sloshsph run reads it as is.\n" + to_toml(cfg);
}

namespace {
// Creates the folder (checking it is writable) and, for a restart, cuts the rows of the
// interrupted run from the checkpoint's step on. Returns the series path.
std::string prepare_series(const std::string& dir, const CheckpointData* restart, const char* name = "timeseries.csv") {
  fs::create_directories(dir);
  const fs::path probe = fs::path(dir) / ".write_test";
  if (!std::ofstream(probe)) throw std::runtime_error("output folder '" + dir + "' is not writable");
  fs::remove(probe);
  const std::string path = (fs::path(dir) / name).string();
  if (restart && fs::exists(path)) {
    const double step = restart->scalar("step");
    std::ifstream in(path);
    std::string kept, line;
    bool header = true;
    while (std::getline(in, line)) {
      if (header || line.empty() || line[0] == '#') {
        header = false;
        kept += line + "\n";
        continue;
      }
      const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
      if (c1 == std::string::npos || c2 == std::string::npos) break; // a partial last row
      if (std::stod(line.substr(c1 + 1, c2 - c1 - 1)) >= step) break;
      kept += line + "\n";
    }
    in.close();
    std::ofstream(path, std::ios::trunc) << kept;
  }
  return path;
}

// A restart writes the columns its series already has, in their order, so that a run begun by an
// earlier version (which lacked a column added since) goes on appending; a column the file has
// and this version does not write is refused by the writer, naming both lists.
std::vector<const SeriesColumn*> columns_of(const std::string& path, std::vector<const SeriesColumn*> ours) {
  std::ifstream in(path);
  std::string first;
  if (!in || !std::getline(in, first) || first.empty()) return ours;
  if (first.back() == '\r') first.pop_back();
  std::vector<const SeriesColumn*> theirs;
  std::stringstream names(first);
  for (std::string name; std::getline(names, name, ',');) {
    const auto c = std::find_if(ours.begin(), ours.end(), [&](const SeriesColumn* s) { return name == s->name; });
    if (c == ours.end()) return ours; // not ours: the writer says what differs
    theirs.push_back(*c);
  }
  return theirs;
}
} // namespace

template <int Dim>
RunOutput<Dim>::RunOutput(const Simulation<Dim>& sim, std::FILE* progress, const CheckpointData* restart)
    : sim_(sim), dir_(sim.config().output.directory), writer_(sim.rank() == 0), progress_(writer_ ? progress : nullptr),
      terminal_(progress_ != nullptr && ::isatty(::fileno(progress_))), start_(std::chrono::steady_clock::now()),
      last_progress_(start_) {
  const StepSize st = sim_.step_size(); // collective
  columns_ = series_columns(sim.config());
  if (writer_) {
    const std::string path = prepare_series(dir_, restart);
    if (restart) columns_ = columns_of(path, std::move(columns_));
    std::vector<Column> header;
    for (const SeriesColumn* c : columns_) header.push_back({c->name, c->unit, c->description});
    series_.emplace(path, std::move(header), restart != nullptr);
    if (sim.ranks() > 1) // the split's own series: timeseries.csv stays the same bytes for any rank count
      split_.emplace(prepare_series(dir_, restart, "parallel.csv"), parallel_columns(), restart != nullptr);
  }
  snapshots_.emplace((fs::path(dir_) / "snapshots").string(), Dim, sim.file_group()); // written by all ranks
  if (restart) {
    const CheckpointData& d = *restart;
    next_series_ = d.scalar("out_next_series");
    next_snapshot_ = d.scalar("out_next_snapshot");
    snapshot_index_ = int(d.scalar("out_snapshot_index"));
    last_snapshot_step_ = long(d.scalar("out_last_snapshot_step"));
    worst_closure_ = d.scalar("out_worst_closure");
    worst_closure_system_ = d.scalars.count("out_worst_closure_system") ? d.scalar("out_worst_closure_system") : 0.0;
    worst_volume_ = d.scalar("out_worst_volume");
    min_wc_ratio_ = d.scalar("out_min_wc_ratio");
    wc_warned_ = d.scalar("out_wc_warned") != 0;
    lambda_warned_ = d.scalars.count("out_lambda_warned") && d.scalar("out_lambda_warned") != 0;
    // Older checkpoints lack the wall time: the summary then counts this process only.
    wall_before_ = d.scalars.count("out_wall_time") ? d.scalar("out_wall_time") : 0.0;
    step_start_ = long(d.scalar("step"));
  }
  // A restart leaves the run's case.toml and derived.toml as the run's start wrote them: the case
  // is the checkpoint's own copy of it, and the derived values describe t = 0 (a restart's state
  // would give no ghosts yet and the current dt bounds).
  const bool keep = restart && fs::exists(fs::path(dir_) / "case.toml") && fs::exists(fs::path(dir_) / "derived.toml");
  if (writer_ && !keep) write_parameters(st);
}

template <int Dim> void RunOutput<Dim>::write_parameters(const StepSize& st) const {
  const Config& cfg = sim_.config();
  {
    std::ofstream f(fs::path(dir_) / "case.toml");
    f << case_file_text(cfg);
    if (!f) throw std::runtime_error("cannot write " + (fs::path(dir_) / "case.toml").string());
  }
  std::ofstream d(fs::path(dir_) / "derived.toml");
  d << "# Quantities derived from the case at t = 0 (SI units).\n"
    << fmt::format("dim = {}\nN = {}\ndr = {:.17g}  # m\nl = {:.17g}  # m, kernel support radius\n", Dim, cfg.N,
                   cfg.dr(), cfg.l())
    << fmt::format("h = {:.17g}  # m, l/2\nn_fluid = {}\nn_ghost = {}\n", cfg.l() / 2, sim_.n_fluid(), sim_.n_images())
    << fmt::format("liquid_mass = {:.17g}  # kg (kg/m in 2D)\ndE = {:.17g}  # J, rho0 g L W H 2A\n",
                   sim_.budget().mass(), sim_.budget().dE())
    << fmt::format("dt_c = {:.17g}  # s\ndt_v = {:.17g}  # s\ndt_a = {:.17g}  # s\n", st.dt_c, st.dt_v, st.dt_a)
    << fmt::format("motion = \"{}\"\n", sim_.describe_motion());
  if (const SpringMass* s = sim_.spring()) {
    const SpringMassParams& p = s->params();
    d << fmt::format("moving_mass = {:.17g}  # kg (kg/m in 2D), M = M_s + M_l of the spring_mass law\n",
                     p.mass_tank + p.mass_liquid)
      << fmt::format("tank_mass = {:.17g}  # kg, M_s\nstiffness = {:.17g}  # N/m, k\n", p.mass_tank, p.stiffness)
      << fmt::format("damping = {:.17g}  # N s/m, c\nfriction_force = {:.17g}  # N, F_c\n", p.damping, p.friction);
  }
  if (!d) throw std::runtime_error("cannot write " + (fs::path(dir_) / "derived.toml").string());
}

template <int Dim> void RunOutput<Dim>::save(CheckpointData& d) const {
  d.scalars["out_next_series"] = next_series_;
  d.scalars["out_next_snapshot"] = next_snapshot_;
  d.scalars["out_snapshot_index"] = snapshot_index_;
  d.scalars["out_last_snapshot_step"] = double(last_snapshot_step_);
  d.scalars["out_worst_closure"] = worst_closure_;
  d.scalars["out_worst_closure_system"] = worst_closure_system_;
  d.scalars["out_worst_volume"] = worst_volume_;
  d.scalars["out_min_wc_ratio"] = min_wc_ratio_;
  d.scalars["out_wc_warned"] = wc_warned_ ? 1.0 : 0.0;
  d.scalars["out_lambda_warned"] = lambda_warned_ ? 1.0 : 0.0;
  d.scalars["out_wall_time"] =
      wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

// Collective: each rank computes the fields of its own particles; they go to the ranks whose rows
// hold them (Simulation::to_rows), and all write the file together.
template <int Dim> void RunOutput<Dim>::snapshot(const Observation<Dim>& obs) {
  if (obs.step == last_snapshot_step_) return;
  last_snapshot_step_ = obs.step;
  const Particles<Dim>& P = obs.particles;
  const std::size_t n = P.n_owned;
  const double mu = sim_.config().mu();
  auto pad = [](const Vec<Dim>& v, double* out) {
    out[0] = v[0];
    out[1] = Dim == 3 ? v[1] : 0.0;
    out[2] = v[Dim - 1];
  };
  std::vector<double> pos(3 * n), vel(3 * n), shift(3 * n), vort(3 * n), normal(3 * n);
  std::vector<double> muT(n), Q(n);
  std::vector<std::int64_t> ids(n), fsf(n);
  for (std::size_t i = 0; i < n; ++i) {
    pad(P.r[i], &pos[3 * i]);
    pad(P.u[i], &vel[3 * i]);
    pad(P.du[i], &shift[3 * i]);
    pad(P.normal[i], &normal[3 * i]);
    const Mat<Dim> G = sim_.scheme().velocity_gradient(P, i); // G(a,b) = d u_a / d x_b
    const Mat<Dim> D = 0.5 * (G + G.transpose()), Wsp = 0.5 * (G - G.transpose());
    if constexpr (Dim == 3) {
      vort[3 * i] = G(2, 1) - G(1, 2);
      vort[3 * i + 1] = G(0, 2) - G(2, 0);
      vort[3 * i + 2] = G(1, 0) - G(0, 1);
    } else { // x-z plane: the only component is along y, omega_y = du/dz - dw/dx
      vort[3 * i] = 0;
      vort[3 * i + 1] = G(0, 1) - G(1, 0);
      vort[3 * i + 2] = 0;
    }
    Q[i] = 0.5 * (Wsp.squaredNorm() - D.squaredNorm()); // eq. (20)
    muT[i] = sim_.scheme().mu_T(P.normD[i]) / mu;
    ids[i] = P.id[i];
    fsf[i] = P.free_surface[i];
  }
  // Row i of the file is particle i, wherever it is owned.
  std::vector<std::vector<double>> in_rows;
  std::vector<SnapshotField> fields;
  auto add = [&](const char* name, int components, const double* local) {
    in_rows.push_back(sim_.to_rows(local, std::size_t(components)));
    fields.push_back({name, components, in_rows.back().data()});
  };
  in_rows.reserve(16);
  add("pressure", 1, P.p.data());
  add("density", 1, P.rho.data());
  add("velocity", 3, vel.data());
  add("shifting_velocity", 3, shift.data());
  add("lambda", 1, P.lambda.data());
  add("normal", 3, normal.data());
  add("strain_rate_norm", 1, P.normD.data());
  add("muT_over_mu", 1, muT.data());
  add("vorticity", 3, vort.data());
  add("Q", 1, Q.data());
  add("mass", 1, P.m.data());
  if (const auto& diag = sim_.scheme().particle_diagnostics(); diag.wall_power.size() == n) { // output.particle_powers
    add("wall_pressure_power", 1, diag.wall_power.data());
    add("shift_power", 1, diag.shift_power.data());
    add("diffusion_rate", 1, diag.stiffness.data());
    add("acceleration", 1, diag.acceleration.data());
  }
  const std::vector<double> pos_rows = sim_.to_rows(pos.data(), 3);
  const std::vector<std::int64_t> id_rows = sim_.to_rows(ids.data()), fsf_rows = sim_.to_rows(fsf.data());
  snapshots_->write(snapshot_index_++, obs.t, obs.step, sim_.rows(), pos_rows.data(), fields,
                    {{"id", id_rows.data()}, {"free_surface", fsf_rows.data()}});
}

template <int Dim> void RunOutput<Dim>::observe(const Observation<Dim>& obs) {
  const Config& cfg = sim_.config();
  const BudgetRow& b = obs.budget;
  const bool last = obs.t >= cfg.end_time * (1 - 1e-12);
  worst_closure_ = std::max(worst_closure_, std::abs(b.closure_rel));
  worst_closure_system_ = std::max(worst_closure_system_, std::abs(b.closure_system_rel));
  worst_volume_ = std::max(worst_volume_, std::abs(b.volume_error));
  min_wc_ratio_ = std::min(min_wc_ratio_, b.wc_ratio);
  if (b.wc_ratio < 10 && !wc_warned_ && progress_) {
    wc_warned_ = true;
    if (line_open_) std::fputc('\n', progress_); // a warning is a line of its own
    line_open_ = false;
    fmt::print(progress_,
               "warning: t = {:.5f} s: c0 = {} m/s is less than 10 max(U, sqrt(dp/rho0)) "
               "(ratio {:.2f}): the weak-compressibility condition (4) is violated\n",
               obs.t, cfg.scheme.c0, b.wc_ratio);
  }
  if (obs.t >= next_series_ || last) {
    // The particle cloud can swell without a change of density (ALE shifting next to dummy walls
    // under lateral forcing, docs/notes/tank_shapes.md): the volume error does not see it, the
    // interior lambda does. Computed for the rows only (a histogram over all particles).
    const double lambda_interior = cfg.wall_model != WallModelKind::Mirror ? sim_.lambda_interior() : 1.0; // collective
    if (lambda_interior < lambda_interior_warn && !lambda_warned_ && progress_) {
      lambda_warned_ = true;
      if (line_open_) std::fputc('\n', progress_);
      line_open_ = false;
      fmt::print(
          progress_,
          "warning: t = {:.5f} s: the median lambda of the interior particles is {:.4f} (below {}): the particles "
          "no longer fill the liquid's volume, and the energy split is not to be trusted (walls other than the "
          "mirror ghosts, with shifting: docs/notes/tank_shapes.md)\n",
          obs.t, lambda_interior, lambda_interior_warn);
    }
    const SeriesRow row{obs.t,
                        obs.step,
                        obs.step_size,
                        obs.report.max_stiffness,
                        obs.tank,
                        b,
                        obs.report.powers,
                        double(obs.report.n_free_surface),
                        double(sim_.interacting_ghosts()),
                        sim_.budget().dE(),
                        lambda_interior};
    std::vector<double> values;
    values.reserve(columns_.size());
    for (const SeriesColumn* c : columns_) values.push_back(c->value(row));
    if (writer_) series_->write_row(values);
    worst_imbalance_ = std::max(worst_imbalance_, sim_.imbalance());
    if (split_)
      split_->write_row({obs.t, double(obs.step), double(sim_.ranks()), sim_.imbalance(), double(sim_.n_halo()),
                         sim_.rebalance_seconds(), double(sim_.rebalances())});
    if (cfg.output.timeseries_interval > 0)
      while (next_series_ <= obs.t) next_series_ += cfg.output.timeseries_interval;
  }
  if (cfg.output.snapshot_interval > 0 && (obs.t >= next_snapshot_ || last)) {
    snapshot(obs);
    while (next_snapshot_ <= obs.t) next_snapshot_ += cfg.output.snapshot_interval;
  }
  const auto now = std::chrono::steady_clock::now();
  now_ = {obs.t, obs.step_size.dt, obs.step, obs.step_size.bound, sim_.n_fluid(), sim_.n_images()};
  rate_.add(std::chrono::duration<double>(now - start_).count(), obs.t);
  const double every =
      terminal_ ? cfg.output.progress_interval : std::max(cfg.output.progress_interval, log_progress_interval);
  if (std::chrono::duration<double>(now - last_progress_).count() >= every || last) {
    flush();
    progress_line(last);
    last_progress_ = now;
  }
}

template <int Dim> void RunOutput<Dim>::end_progress() {
  if (!progress_) return;
  if (now_.step >= 0 && now_.step != printed_step_) progress_line(true);
  else if (line_open_) std::fputc('\n', progress_);
  line_open_ = false;
  std::fflush(progress_);
}

template <int Dim> void RunOutput<Dim>::progress_line(bool final) {
  if (!progress_) return;
  const Config& cfg = sim_.config();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = cfg.end_time > 0 ? now_.t / cfg.end_time : 1.0;
  const double rate = rate_.rate(wall, now_.t);
  const std::string eta = now_.t >= cfg.end_time * (1 - 1e-12) ? "0"
                          : rate > 0                           ? fmt::format("{:.0f}", (cfg.end_time - now_.t) / rate)
                                                               : "?";
  // Several ranks: how many, and their threads (one process: the line as it always was).
  const std::string ranks =
      sim_.ranks() > 1 ? fmt::format("on {} ranks x {} threads  ", sim_.ranks(), omp_get_max_threads()) : "";
  // On a terminal the line is rewritten in place; trailing blanks clear a longer previous one.
  fmt::print(progress_,
             "{}t = {:.5f} / {:.5f} s ({:5.1f}%)  step {}  dt = {:.3e} s ({})  particles {} + {} ghosts  "
             "{}wall {:.1f} s  ETA {} s{}",
             terminal_ ? "\r" : "", now_.t, cfg.end_time, 100 * frac, now_.step, now_.dt, dt_bound_name(now_.bound),
             now_.n_owned, now_.n_ghost, ranks, wall, eta, terminal_ ? (final ? "   \n" : "   ") : "\n");
  line_open_ = terminal_ && !final;
  printed_step_ = now_.step;
  std::fflush(progress_);
}

namespace {
// One quantity of the summary, written once: a row of summary.md and an entry of summary.json.
struct SummaryRow {
  std::string key;    // summary.json
  std::string label;  // summary.md
  double value;       // SI; summary.json keeps every digit
  std::string shown;  // the value as summary.md prints it
  std::string si;     // the unit of `value` ("" when none)
  std::string remark; // what summary.md adds after the unit
};

std::string markdown(const std::vector<SummaryRow>& rows) {
  std::string md = "| quantity | value | unit |\n|---|---|---|\n";
  for (const SummaryRow& r : rows) {
    const std::string unit = r.si + r.remark;
    md += fmt::format("| {} | {} |{}|\n", r.label, r.shown, unit.empty() ? " " : " " + unit + " ");
  }
  return md;
}

nlohmann::ordered_json json(const std::vector<SummaryRow>& rows) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const SummaryRow& r : rows) j[r.key] = {{"value", r.value}, {"unit", r.si}, {"label", r.label}};
  return j;
}
} // namespace

template <int Dim> void RunOutput<Dim>::finish(const Observation<Dim>& last, const std::string& status) {
  end_progress();
  if (!writer_) return;
  flush();
  const Config& cfg = sim_.config();
  const BudgetRow& b = last.budget;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double dE = sim_.budget().dE();
  const double rate = wall > 0 ? double(sim_.n_fluid()) * double(last.step - step_start_) / wall : 0.0;
  const int threads = omp_get_max_threads();
  auto g6 = [](double v) { return fmt::format("{:.6g}", v); };
  auto e3 = [](double v) { return fmt::format("{:.3e}", v); };
  auto of_dE = [dE](double v) { return fmt::format(" ({:.4f} dE)", v / dE); };
  const double gap = b.E_D_total - b.W_ext_dyn;
  const std::vector<SummaryRow> rows = {
      {"simulated_time", "simulated time", last.t, g6(last.t), "s", ""},
      {"steps", "steps", double(last.step), fmt::format("{}", last.step), "", ""},
      {"fluid_particles", "fluid particles", double(sim_.n_fluid()), fmt::format("{}", sim_.n_fluid()), "", ""},
      {"ranks", "MPI ranks (processes)", double(sim_.ranks()), fmt::format("{}", sim_.ranks()), "",
       fmt::format("(x {} OpenMP thread(s) each)", threads)},
      {"threads", "OpenMP threads per rank", double(threads), fmt::format("{}", threads), "", ""},
      {"imbalance_max", "largest load imbalance measured at a sort (this process)", worst_imbalance_,
       fmt::format("{:.3f}", worst_imbalance_), "", "(largest rank's work / mean; 1 on one rank; parallel.csv)"},
      {"wall_time", "wall time", wall_before_ + wall, fmt::format("{:.1f}", wall_before_ + wall), "s",
       step_start_ > 0 ? fmt::format(", all processes of the run; this one: {:.1f} s from step {}", wall, step_start_)
                       : ""},
      {"particle_steps_per_second", "particle-steps per second", rate, fmt::format("{:.4g}", rate), "1/s",
       fmt::format(", all ranks, {} rank(s) x {} thread(s) = {} cores, pair kernels for {}", sim_.ranks(), threads,
                   sim_.ranks() * threads, isa_name(active_isa()))},
      {"dE", "dE = rho0 g L W H 2A", dE, g6(dE), "J", ""},
      {"E_D_V", "E_D resolved viscous", b.E_D_viscous, g6(b.E_D_viscous), "J", of_dE(b.E_D_viscous)},
      {"E_D_turb", "E_D sub-grid", b.E_D_turbulent, g6(b.E_D_turbulent), "J", of_dE(b.E_D_turbulent)},
      {"E_D_delta", "E_D density diffusion", b.E_D_diffusion, g6(b.E_D_diffusion), "J", of_dE(b.E_D_diffusion)},
      {"E_D_shift", "E_D shifting", b.E_D_shifting, g6(b.E_D_shifting), "J", of_dE(b.E_D_shifting)},
      {"E_D", "E_D total", b.E_D_total, g6(b.E_D_total), "J", of_dE(b.E_D_total)},
      {"W_ext_dyn", "W_ext^dyn (work of the tank on the liquid, eq. 18)", b.W_ext_dyn, g6(b.W_ext_dyn), "J",
       of_dE(b.W_ext_dyn)},
      {"eq19_gap", "eq. (19) gap E_D - W_ext^dyn", gap, g6(gap), "J", of_dE(gap)},
      {"closure_rel_absmax", "largest closure residual", worst_closure_, e3(worst_closure_), "dE", ""},
      {"particles_put_back", "particles put back inside the tank", double(sim_.clipped()),
       fmt::format("{}", sim_.clipped()), "", fmt::format("(energy {:.3e} J)", b.E_wall_clip)},
      {"neighbour_builds", "neighbour-list builds (this process)", sim_.scheme().neighbour_builds(),
       fmt::format("{:.0f}", sim_.scheme().neighbour_builds()), "",
       fmt::format("(4 per step without reuse; scheme.neighbour_skin = {})", cfg.scheme.neighbour_skin)},
      {"volume_error_absmax", "largest volume error", worst_volume_, e3(worst_volume_), "", ""},
      {"wc_ratio_min", "smallest c0 / max(U, sqrt(dp/rho0))", min_wc_ratio_, fmt::format("{:.3g}", min_wc_ratio_), "",
       fmt::format("(eq. 4 wants >= 10{})", min_wc_ratio_ < 10 ? ": VIOLATED" : "")},
  };
  std::string md = fmt::format("# Summary of run `{}`\n\nstatus: {}\n\n", cfg.name, status) + markdown(rows);
  nlohmann::ordered_json j = {
      {"name", cfg.name}, {"status", status}, {"instruction_set", isa_name(active_isa())}, {"quantities", json(rows)}};
  if (sim_.spring()) {
    const double E_tank0 = sim_.budget().E_tank0(), E_tank = b.E_K_tank + b.E_spring;
    const double share = E_tank0 - E_tank != 0 ? b.E_D_total / (E_tank0 - E_tank) : 0.0;
    const std::vector<SummaryRow> spring = {
        {"E_tank0", "tank + spring energy at t = 0", E_tank0, g6(E_tank0), "J", ""},
        {"E_tank", "tank + spring energy now (E_K_tank + E_spring)", E_tank, g6(E_tank), "J", ""},
        {"E_D_struct_V", "E_D structural viscous", b.E_D_struct_viscous, g6(b.E_D_struct_viscous), "J",
         of_dE(b.E_D_struct_viscous)},
        {"E_D_struct_C", "E_D Coulomb friction", b.E_D_struct_coulomb, g6(b.E_D_struct_coulomb), "J",
         of_dE(b.E_D_struct_coulomb)},
        {"E_D_liquid", "E_D liquid (total above)", b.E_D_total, g6(b.E_D_total), "J",
         fmt::format(" ({:.4f} of the energy lost by tank + spring)", share)},
        {"closure_system_rel_absmax", "largest closure residual of tank + spring + liquid", worst_closure_system_,
         e3(worst_closure_system_), "dE", ""},
    };
    md += fmt::format("\n## The tank on springs\n\n{}\n\n", sim_.describe_motion()) + markdown(spring);
    j["spring_mass"] = {{"motion", sim_.describe_motion()}, {"quantities", json(spring)}};
  }
  fileutil::write_file_atomically((fs::path(dir_) / "summary.md").string(), md);
  fileutil::write_file_atomically((fs::path(dir_) / "summary.json").string(), j.dump(1) + "\n");
}

template class RunOutput<2>;
template class RunOutput<3>;

} // namespace sloshsph

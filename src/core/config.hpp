#pragma once
// The effective parameters of a run, as read from the TOML case file (io/case_file) and the
// command line. SI units throughout; each field says its unit. Defaults are the paper's values.
#include <limits>
#include <string>
#include <vector>

namespace sloshsph {

enum class WallType { FreeSlip, NoSlip };
// How the walls are represented (walls.model): mirror ghosts of the box (MirrorWalls) or dummy
// particles with Adami's extrapolated pressure (DummyWalls, issue 55).
enum class WallModelKind { Mirror, Dummy, Image };
// The discrete div(rho du) of the ALE continuity (5): the paper's sum or the difference form.
enum class AleDivergence { Sum, Difference };
enum class PairPrecision { Single, Double };
enum class MotionLawKind { Rest, Constant, Release, Table, SpringMass };
enum class EnvelopeKind { Exponential, Linear };
enum class TableColumn { Displacement, Acceleration };
// What a table law does after its last time, when end_time is later (motion.after_table).
enum class TableEnd { Error, Hold };
// The law of one axis of the tank's rigid motion besides the vertical one: a translation along x or
// y ([motion_x], [motion_y]) or a rotation about the pivot ([motion_roll], [motion_pitch], [motion_yaw]).
enum class AxisLawKind { Rest, Harmonic, Table };
enum class InitialFlow { Rest, TaylorGreen, Shear, StandingWave };

struct FluidConfig {
  std::string preset = "oil";    // "water", "oil" or "custom"
  double rho0 = 900.0;           // kg/m^3, reference density (p = 0 at the free surface)
  double nu = 5e-5;              // m^2/s, kinematic viscosity
  double surface_tension = 0.03; // N/m, only shapes the initial meniscus
};

// The tank's outer shape (tank.shape): the box [0, L] x [0, W] x [0, D], the horizontal circular
// cylinder inscribed in it (axis along y, diameter L = D; a disc in the x-z plane in 2D), or a
// closed triangle mesh read from an STL file (tank.mesh, 3D) that lies within the box.
enum class TankShape { Box, Cylinder, Mesh };

// A baffle (one [[tank.baffles]] table): a vertical plate across the whole tank, normal to x, with
// an optional rectangular opening.
struct BaffleConfig {
  double x = 0;               // m, the plate's mid-plane
  double thickness = 0;       // m
  std::vector<double> hole_z; // m, [z_lo, z_hi] of the opening; empty: no opening
  std::vector<double> hole_y; // m, [y_lo, y_hi] of the opening (3D); empty: the whole width
  bool operator==(const BaffleConfig&) const = default;
};

struct TankConfig {
  TankShape shape = TankShape::Box;
  double length = 0.10;              // m, x extent L
  double width = 0.06;               // m, y extent W (3D only)
  double height = 0.06;              // m, z extent D
  std::vector<BaffleConfig> baffles; // in increasing x
  std::string mesh_file;             // tank.mesh (shape = Mesh): the STL file, resolved against the case's folder
};

// The liquid at t = 0: a layer of depth `height`, or a block [block_min, block_max] (dam break).
struct FillConfig {
  double height = 0.03;          // m, H: depth of the layer, also the length scale of N = H/dr
  double contact_angle = 45.0;   // deg, static meniscus at each lateral wall
  bool meniscus = true;          // false: flat surface
  bool block = false;            // true: fill the box [block_min, block_max] instead of a layer
  std::vector<double> block_min; // m, Dim entries (x[, y], z)
  std::vector<double> block_max; // m
  int packing = -1;              // iterations of the packing against the walls (particles/packing.hpp);
                                 // -1: automatic (packing_iterations)
};

// Velocity field at t = 0 (docs/case_file.md has the formulas). Known-answer flows for the
// verification cases: the Taylor-Green vortex and a sinusoidal shear in a periodic box, and the
// first linear sloshing mode of the layer at the instant of zero elevation.
struct InitialConfig {
  InitialFlow flow = InitialFlow::Rest;
  double amplitude = 0.0; // m/s (taylor_green, shear: U) or m (standing_wave: surface elevation a)
};

// One axis of the tank's motion besides the vertical law of [motion] (docs/motion_laws.md): a
// displacement (m) along x or y, or an angle (deg) about an axis through the pivot.
struct AxisLawConfig {
  AxisLawKind law = AxisLawKind::Rest;
  // Harmonic law: d = A (1 - cos(2 pi f (t - t_start))) for `cycles` periods, at rest before and after.
  double amplitude = 0.0; // m (translation) or deg (rotation), A
  double frequency = 1.0; // Hz, f
  double t_start = 0.0;   // s
  double cycles = 1.0;    // periods, a multiple of 1/2 (the velocity is zero at the end); 0 = to the end of the run
  // Table law: as motion.file / motion.column / motion.after_table, along this axis.
  std::string table_file;
  TableColumn table_column = TableColumn::Displacement;
  TableEnd after_table = TableEnd::Error;
};

struct MotionConfig {
  MotionLawKind law = MotionLawKind::Release;
  double acceleration = 0.0; // m/s^2, Constant law: a_tank
  // Release law: at rest until t_release, then z = A_r - A(t) cos(2 pi f0 (t - t_release)).
  double frequency = 6.51;   // Hz, f0
  double t_release = 0.077;  // s
  double amplitude = 0.0595; // m, A_r = A(t_release)
  EnvelopeKind envelope = EnvelopeKind::Exponential;
  double decay_time = 0.877; // s, tau: A = A_r exp(-(t-t_r)/tau) or A_r (1 - (t-t_r)/tau)
  // Table law: CSV with a time column (s) and a displacement (m) or acceleration (m/s^2) column.
  std::string table_file; // path, relative to the case file
  TableColumn table_column = TableColumn::Displacement;
  // A table that ends before end_time: Error = refused (the tank would stop dead, v jumping to
  // 0); Hold = held at rest at its last z, as asked for.
  TableEnd after_table = TableEnd::Error;
  // Spring-mass law (coupled, tank/spring_mass.hpp): released at t_release from `amplitude` below
  // the static equilibrium, natural frequency `frequency` with the liquid moving rigidly. The
  // experiment's values are not public: docs/motion_laws.md gives the assumptions behind these.
  double mass = 0.0;          // kg (kg/m in 2D), total moving mass M incl. the liquid; 0 = derived
  double mass_ratio = 10.0;   // M / liquid mass, when neither mass nor stiffness is given
  double stiffness = 0.0;     // N/m (per m of width in 2D), k; 0 = M (2 pi f0)^2
  double damping_ratio = 0.0; // zeta_s: viscous structural damping c = 2 zeta_s M (2 pi f0)
  double friction = 0.0;      // mu: Coulomb friction F_c = mu M g
  AxisLawConfig lateral[2];   // along x and along y (3D)
  // Rotations about the pivot: roll about x, pitch about y, yaw about z (3D), composed as
  // Q = R_z(yaw) R_y(pitch) R_x(roll) (tank axes to inertial axes). 2D turns about y only.
  AxisLawConfig rotation[3];
  std::vector<double> pivot; // m, Dim entries in tank coordinates: the point the tank turns about
  bool translates() const { return lateral[0].law != AxisLawKind::Rest || lateral[1].law != AxisLawKind::Rest; }
  bool rotates() const {
    for (const AxisLawConfig& r : rotation)
      if (r.law != AxisLawKind::Rest) return true;
    return false;
  }
};

struct SchemeConfig {
  double c0 = 40.0;           // m/s, artificial speed of sound, eq. (3)
  double kernel_radius = 0.0; // l / dr; 0 = paper default (2.7 in 3D, 4 in 2D)
  double C_S = 0.18;          // Smagorinsky constant, eq. (8)
  double C_delta = 6.0;       // density-diffusion LES constant, eq. (6)
  double mu_T_cap = 0.1;      // mu^T_ij <= mu_T_cap l c0 rho0 / K, after eq. (8)
  double delta_cap = 0.1;     // delta_ij <= delta_cap l c0, after eq. (8)
  double R_shift = 0.2;       // R of eq. (9)
  double n_shift = 4.0;       // exponent n of eq. (9)
  double U_max = 2.33;        // m/s, reference velocity of eq. (9)
  bool shifting = true;       // particle shifting on/off
  bool density_diffusion = true;
  bool les = true;            // Smagorinsky sub-grid viscosity on/off
  double cfl_viscous = 0.031; // eq. (10)
  double cfl_acceleration = 0.3;
  double cfl_sound = 0.6;
  // Not in the paper: dt_d = cfl_diffusion / max_i sum_j F_ij V_j (2 delta_ij + K (mu + mu^T_ij)/rho_i)
  // bounds dt lambda of the explicit diffusion of (6) and (8); 0 = off (the paper's eq. 10 alone).
  // Wherever the shear puts delta_ij at its cap, the sound step of (10) gives dt lambda ~ 2: stable
  // (RK4 allows 2.78), but the RK4-weighted powers of such modes then miss their energy change, and
  // with eq. (10) alone the budget of the paper's 2D oil case at N = 22 closes only to 1.2% of dE at
  // t_f (2.7% of dE for water at 3 T); at 0.5, to 1.3e-5 dE at 3 T in 2.9 times the steps
  // (docs/notes/free_surface_shifting.md).
  double cfl_diffusion = 0.5;
  // Not in the paper (docs/scheme.md, section 5): false = the hydrostatic correction of a
  // wall ghost whose source is a free-surface particle is applied only where it raises the ghost
  // pressure, so no wall pulls a splash onto itself; true = always applied.
  bool ghost_tension_at_surface = false;
  // Not in the paper: true = a wall ghost's pressure may be negative, so a stretched particle and
  // its image pull it onto the wall (suction: liquid stays on the lid); false = ghost pressures
  // are kept >= 0, walls push and never pull, but walls at rest then do pressure work (2.96 dE
  // in the paper's oil case at N = 22): a diagnostic, not a fix (docs/notes/wall_suction.md).
  bool wall_suction = true;
  // Not in the paper, a diagnostic: the state equation (3) is cut at this pressure (Pa, <= 0),
  // p = max(c0^2 (rho - rho0), min_pressure), a cavitation pressure for every particle and so for
  // its wall images; E_C (12) comes from the same state equation, so the budget stays exact and
  // mirrored pairs still do no work. -inf (the default) = the paper's linear (3), no cut
  // (docs/notes/wall_suction.md, "Cutting the tension").
  double min_pressure = -std::numeric_limits<double>::infinity();
  // Not in the paper: true = the inviscid terms of (5) (continuity, ALE momentum) see the ghosts'
  // no-slip velocity (reversed); false = they see the free-slip (mirrored) velocity, the viscous
  // terms (8) and <grad u>^L still the no-slip one. Same for free-slip walls.
  bool no_slip_continuity = false;
  // Not in the paper, a diagnostic: the div(rho du) of the ALE continuity (5) as the paper's
  // sum (rho_j du_j + rho_i du_i) . gradW V_j, which conserves the total mass flux but adds
  // 2 rho_i du_i . sum_j gradW V_j wherever the kernel is not full or particles are disordered,
  // or as the difference (rho_j du_j - rho_i du_i), which is exact for uniform fields and does not
  // conserve it (docs/notes/shifting_source.md).
  AleDivergence ale_divergence = AleDivergence::Sum;
  // Not physics: the precision of the pair arithmetic (scheme/pair_kernels.hpp). Single is the
  // fast default (docs/performance.md, its error budget); double gives the pair sums to double
  // round-off (verification, the round-off tests). The state and all sums over particles are double.
  PairPrecision pair_precision = PairPrecision::Single;
  // Not in the paper: true = the shifting velocity du (9), the free-surface flags and normals are
  // computed at the first stage of each RK4 step and kept through its other stages, so that the
  // right-hand side is smooth within a step and the energy budget closes; false = recomputed at
  // every stage (docs/scheme.md, section 4.1).
  bool shifting_per_step = true;
  double dt_max = 0.0; // s, optional extra upper bound on dt (0 = none)
  // Not physics: the neighbour list reaches l (1 + neighbour_skin) and is reused over RK stages and
  // steps until a particle has moved half the skin; results do not depend on it (bitwise).
  double neighbour_skin = 0.1;
  double gravity = 9.81; // m/s^2
  // Free-surface detection and shifting treatment (docs/scheme.md, section 3.2).
  double fs_lambda_surface = 0.2;
  double fs_lambda_interior = 0.75;
  double fs_lambda_freeze = 0.55;
  double fs_normal_angle = 15.0; // deg
  // Not in the paper: true = du is also frozen where lambda < fs_lambda_freeze outside the
  // detected free-surface region (isolated fringes that the scan test misses).
  bool fs_freeze_outside = false;
  // Not in the paper, a diagnostic: true = the earlier rule that kept an inward du (n . du < 0)
  // and a du without a normal untouched in the free-surface region; the paper removes the normal
  // component whatever its sign (docs/notes/free_surface_shifting.md). Not for results.
  bool fs_keep_inward = false;
};

struct OutputConfig {
  std::string directory = "runs/default";   // relative to the working directory
  double timeseries_interval = 0.0;         // s of simulated time; 0 = every step
  double snapshot_interval = 0.0154;        // s; 0 = no snapshots
  double progress_interval = 2.0;           // s of wall time between progress lines
  double checkpoint_interval = 0.0;         // s of simulated time between checkpoints; 0 = none
  double checkpoint_wall_interval = 1800.0; // s of wall time between checkpoints; 0 = none
  // Snapshots also carry the per-particle powers of the rates pass (wall pressure, shifting), the
  // diffusion rate of dt_d and |du/dt|: for finding where a violent phase goes wrong; off = no cost.
  bool particle_powers = false;
};

struct Config {
  std::string case_file; // path it was read from ("" when built in code)
  std::string name = "case";
  int dim = 2;             // 2 (x-z plane) or 3
  int N = 22;              // H / dr
  double end_time = 0.462; // s
  int threads = 0;         // OpenMP threads, 0 = runtime default
  FluidConfig fluid;
  TankConfig tank;
  FillConfig fill;
  MotionConfig motion;
  WallType walls = WallType::NoSlip;
  WallModelKind wall_model = WallModelKind::Mirror;
  // Bit a set: solver axis a (x, z in 2D; x, y, z in 3D) is periodic instead of walled.
  unsigned periodic = 0;
  InitialConfig initial;
  SchemeConfig scheme;
  OutputConfig output;

  double dr() const { return fill.height / N; }
  double l() const { return (scheme.kernel_radius > 0 ? scheme.kernel_radius : (dim == 3 ? 2.7 : 4.0)) * dr(); }
  double mu() const { return fluid.rho0 * fluid.nu; }
  double K() const { return 2.0 * (dim + 2); } // the constant of the viscous term, eq. (8)
  // The caps after eq. (8): delta_ij <= delta_max(), mu^T_ij <= mu_T_max().
  double delta_max() const { return scheme.delta_cap * l() * scheme.c0; }
  double mu_T_max() const { return scheme.mu_T_cap * l() * scheme.c0 * fluid.rho0 / K(); }
};

// The packing's iterations (particles/packing.hpp): fill.packing when given, else
// kDefaultPackingIterations with moving images in a tank that is not a box and a layer fill (a
// box's lattice meets its walls at half a spacing already; dummy walls stand on the lattice), else
// none. A box with baffles is not packed (the packing does not see the plates, case_schema refuses
// it): its plates' faces should lie half a spacing from the lattice.
constexpr int kDefaultPackingIterations = 200;
inline int packing_iterations(const Config& c) {
  if (c.fill.packing >= 0) return c.fill.packing;
  const bool box = c.tank.shape == TankShape::Box;
  return c.wall_model == WallModelKind::Image && !box && !c.fill.block ? kDefaultPackingIterations : 0;
}

} // namespace sloshsph

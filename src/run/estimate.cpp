#include "run/estimate.hpp"

#include "scheme/isa.hpp"

#include "kernel/wendland.hpp"
#include "run/fill_count.hpp"
#include "run/output.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <string>

namespace sloshsph {

namespace {
// Measured by bench/run_benchmark.sh (docs/performance.md, 2-core AMD EPYC VM, 2026-12-24, the
// pair kernels in single precision on AVX-512; rounded down from the 2-thread rows, 170 000 and
// 285 000): particle-steps per core-second and peak resident bytes per particle.
constexpr double throughput_3d = 160000, throughput_2d = 270000;
// The same on the other instruction sets, one thread, 3D N = 22: x86-64-v3 (AVX2) 163 000,
// x86-64-v2 134 000, against 174 000 on x86-64-v4: slower by these factors.
double slowdown(Isa isa) { return isa == Isa::x86_64_v4 ? 1.0 : isa == Isa::x86_64_v3 ? 1.1 : 1.3; }
// Bytes: above the measured 936 (3D N = 22, of which 176 fixed) and ~500 (2D N = 50 less the fixed size).
constexpr double bytes_per_particle_3d = 950, bytes_per_particle_2d = 700, bytes_base = 50e6;
// One snapshot row: position (3) + 19 double components + 3 int64 (id, flag, connectivity).
constexpr double snapshot_bytes_per_particle = (3 + 19 + 3) * 8.0;
constexpr double csv_bytes_per_value = 24;

// The leading term of the peak tank acceleration: A w^2 at the release (release and spring-mass
// laws), a0 for the constant law; a table is not read here.
double peak_tank_acceleration(const MotionConfig& m) {
  const double w = 2 * std::numbers::pi * m.frequency;
  switch (m.law) {
    case MotionLawKind::Release:
    case MotionLawKind::SpringMass:
      return std::abs(m.amplitude) * w * w;
    case MotionLawKind::Constant:
      return std::abs(m.acceleration);
    default:
      return 0.0;
  }
}

double mem_available() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return 0;
}
} // namespace

template <int Dim> RunEstimate estimate_run(const Config& cfg, int threads) {
  RunEstimate e;
  e.machine_memory = mem_available();
  // Counted from the lattice formula, not built: the memory check must come first, at any N.
  const FillCount fc = count_fill<Dim>(cfg, *make_tank_geometry<Dim>(cfg), cfg.l() * (1 + cfg.scheme.neighbour_skin));
  e.n_fluid = fc.fluid;
  e.n_ghost = fc.ghosts;
  e.counts_exact = fc.exact;
  e.counts_about = fc.exact ? "" : fc.about;
  const double per_particle = Dim == 3 ? bytes_per_particle_3d : bytes_per_particle_2d;
  const double n = e.n_fluid;
  e.memory_bytes = bytes_base + n * per_particle;
  const SchemeConfig& s = cfg.scheme;
  e.dt0 = s.cfl_sound * cfg.l() / s.c0;
  const double dt_v = cfg.mu() > 0 ? s.cfl_viscous * cfg.l() * cfg.l() * cfg.fluid.rho0 / cfg.mu() : INFINITY;
  if (dt_v < e.dt0) {
    e.dt0 = dt_v;
    e.dt0_bound = "viscous";
  }
  if (s.dt_max > 0 && s.dt_max < e.dt0) {
    e.dt0 = s.dt_max;
    e.dt0_bound = "dt_max";
  }
  e.steps_min = std::ceil(cfg.end_time / e.dt0);
  // sum_j F_ij V_j over the lattice within l, then the stiffness of rates_pass with the caps:
  // 2 delta_ij + K (mu + mu^T_ij) / rho0 with delta_ij and mu^T_ij at their caps (Config).
  const WendlandC2<Dim> kernel(cfg.l());
  const int reach = static_cast<int>(std::ceil(cfg.l() / cfg.dr()));
  double sum_F = 0;
  std::array<int, Dim> k{};
  k.fill(-reach);
  for (bool more = true; more;) {
    double r2 = 0;
    for (int a = 0; a < Dim; ++a) r2 += double(k[a]) * k[a];
    const double r = std::sqrt(r2) * cfg.dr();
    if (r > 0 && r < cfg.l()) sum_F += kernel.F(r) * std::pow(cfg.dr(), Dim);
    more = false;
    for (int a = 0; a < Dim && !more; ++a) {
      if (k[a] < reach) {
        ++k[a];
        more = true;
      } else {
        k[a] = -reach;
      }
    }
  }
  const double K = cfg.K();
  const double diffusivity = (s.density_diffusion ? 2.0 * cfg.delta_max() : 0.0) +
                             K * (cfg.mu() + (s.les ? cfg.mu_T_max() : 0.0)) / cfg.fluid.rho0;
  e.dt_capped = s.cfl_diffusion > 0 && sum_F * diffusivity > 0 ? s.cfl_diffusion / (sum_F * diffusivity) : INFINITY;
  e.steps_max = std::ceil(cfg.end_time / std::min(e.dt0, e.dt_capped));
  e.threads = std::max(1, threads);
  e.throughput = (Dim == 3 ? throughput_3d : throughput_2d) / slowdown(active_isa());
  e.wall_s_min = n * e.steps_min / (e.throughput * e.threads);
  e.wall_s_max = n * e.steps_max / (e.throughput * e.threads);
  e.snapshots =
      cfg.output.snapshot_interval > 0 ? long(std::floor(cfg.end_time / cfg.output.snapshot_interval)) + 2 : 1;
  e.snapshot_bytes = double(e.snapshots) * n * snapshot_bytes_per_particle;
  const double rows = cfg.output.timeseries_interval > 0 ? cfg.end_time / cfg.output.timeseries_interval : e.steps_min;
  e.timeseries_bytes = rows * double(series_columns(cfg).size()) * csv_bytes_per_value;
  e.peak_tank_acceleration = peak_tank_acceleration(cfg.motion);
  e.compression = (cfg.scheme.gravity + e.peak_tank_acceleration) * cfg.fill.height / (s.c0 * s.c0);
  return e;
}

double step_seconds_on_ranks(double n, double ranks, int dim, double throughput) {
  const double per_rank = n / ranks;
  // A rank in the middle of the split: a cube (square) of per_rank particles with a halo of k
  // layers on each face; the bytes a halo particle costs a step (docs/performance.md, measured in 3D).
  const double k = dim == 3 ? 2.5 : 4.0, bytes = dim == 3 ? 686.0 : 469.0;
  const double side = std::pow(per_rank, 1.0 / dim), halo = std::pow(side + 2 * k, dim) - per_rank;
  const double compute = per_rank / throughput;
  if (ranks <= 1) return compute;
  const double exchanges = 16 * 0.5e-6 * ranks, volume = bytes * halo / 5e9, reductions = 22 * 2e-6 * std::log2(ranks);
  return compute + exchanges + volume + reductions;
}

double ranks_for_wall(double n, double steps, double wall_s, int dim, double throughput, double* best, double* at) {
  double shortest = INFINITY, where = 1;
  for (double P = 1; P <= std::max(1.0, n); P = std::ceil(P * 1.05)) {
    const double wall = steps * step_seconds_on_ranks(n, P, dim, throughput);
    if (wall <= wall_s) return P;
    if (wall < shortest) {
      shortest = wall;
      where = P;
    }
    if (P > 4 * where && P > 64) break; // past the model's best: only the exchanges grow
  }
  if (best) *best = shortest;
  if (at) *at = where;
  return 0;
}

double parse_wall(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = used ? text.substr(used) : "";
  const double scale = unit.empty() || unit == "h" ? 3600.0
                       : unit == "d"               ? 86400.0
                       : unit == "min"             ? 60.0
                       : unit == "s"               ? 1.0
                                                   : 0.0;
  if (!used || scale == 0 || !(v > 0) || !std::isfinite(v))
    throw std::invalid_argument("--wall '" + text +
                                "': a positive wall time such as 36h, 2d, 90min or 600s (a bare number is hours)");
  return v * scale;
}

std::string describe(const RunEstimate& e, const Config& cfg, double wall_s) {
  auto gib = [](double b) { return b / (1024.0 * 1024.0 * 1024.0); };
  std::string s;
  s += fmt::format("case {}: {}D, N = {}, dr = {:.4g} m, l = {:.4g} m\n", cfg.name, cfg.dim, cfg.N, cfg.dr(), cfg.l());
  s += fmt::format("particles: {:.0f} fluid, {:.0f} wall {} at t = 0{}\n", e.n_fluid, e.n_ghost,
                   cfg.wall_model == WallModelKind::Dummy ? "particles" : "ghosts",
                   e.counts_exact ? "" : fmt::format(" (about: {})", e.counts_about));
  s += fmt::format("memory: about {:.2f} GiB (machine: {:.1f} GiB available)\n", gib(e.memory_bytes),
                   gib(e.machine_memory));
  s += fmt::format(
      "dt at t = 0: {:.3e} s ({} bound of eq. 10); steps to t = {} s: at least {:.0f} (impacts shrink dt: the paper "
      "needed 1.4 times end_time/dt_c)\n",
      e.dt0, e.dt0_bound, cfg.end_time, e.steps_min);
  const bool capped = std::isfinite(e.dt_capped);
  if (capped)
    s += fmt::format(
        "  about {:.0f} if the diffusion bound binds throughout with delta_ij and mu^T_ij at their caps (dt = {:.3e} s "
        "at scheme.cfl_diffusion = {} on a regular lattice, less where particles cluster)\n",
        e.steps_max, std::min(e.dt0, e.dt_capped), cfg.scheme.cfl_diffusion);
  else s += "  the diffusion bound is off (scheme.cfl_diffusion = 0: eq. 10 alone)\n";
  s += fmt::format("wall time: {:.0f} s ({:.2f} h) at the sound bound", e.wall_s_min, e.wall_s_min / 3600);
  if (capped)
    s += fmt::format(", {:.0f} s ({:.2f} h) at the capped diffusion bound", e.wall_s_max, e.wall_s_max / 3600);
  s += fmt::format(
      ", on {} thread(s) at {:.0f} particle-steps per core-second with the pair kernels for {} "
      "(docs/performance.md)\n",
      e.threads, e.throughput, isa_name(active_isa()));
  if (wall_s > 0) {
    auto need = [&](double steps, const char* bound) {
      double best = 0, at = 0;
      const double P = ranks_for_wall(e.n_fluid, steps, wall_s, cfg.dim, e.throughput, &best, &at);
      return P > 0 ? fmt::format("{:.0f} rank{} x 1 thread at the {}", P, P > 1 ? "s" : "", bound)
                   : fmt::format(
                         "no rank count at the {} (the shortest, {:.3g} h, on {:.0f} ranks: beyond them "
                         "the exchanges cost more than they save)",
                         bound, best / 3600, at);
    };
    s += fmt::format("for a wall time of {:.4g} h under mpirun: {}", wall_s / 3600, need(e.steps_min, "sound bound"));
    if (capped) s += "; " + need(e.steps_max, "capped diffusion bound");
    s += " (the communication model of docs/performance.md: an assumed 5 GB/s network, not measured)\n";
  }
  s += fmt::format("output: {} snapshots, {:.2f} GiB; time series {:.3f} GiB\n", e.snapshots, gib(e.snapshot_bytes),
                   gib(e.timeseries_bytes));
  s += wall_model_note(cfg);
  const std::string absurd = absurd_cost(e, cfg);
  if (!absurd.empty()) s += "warning: " + absurd + ": `run` refuses it unless --force\n";
  return s;
}

std::string wall_model_note(const Config& cfg) {
  if (cfg.wall_model == WallModelKind::Image && cfg.tank.shape != TankShape::Box) // a box's faces are planes
    return "note: moving images at a curved wall: at rest they hold the bottom pressure within 0.14% (the disc "
           "and the cylinder of cases/test), in motion the half-full disc's sloshing period within 0.04% and "
           "the rotating cylinder's paraboloid within 0.75%; not yet run at the paper's violence "
           "(docs/notes/wall_models.md)\n";
  // The swelling needs the shifting (docs/notes/tank_shapes.md): none without it.
  if (cfg.wall_model != WallModelKind::Dummy || !cfg.scheme.shifting ||
      !(cfg.motion.translates() || cfg.motion.rotates()))
    return "";
  return "note: dummy walls under a lateral or turning motion: the particle cloud next to them can swell "
         "(docs/notes/tank_shapes.md), which flattens the liquid and falsifies its energy split; the time "
         "series' lambda_interior shows it, and the run warns below 0.9\n";
}

std::string absurd_cost(const RunEstimate& e, const Config& cfg) {
  if (!(e.steps_min <= absurd_steps))
    return fmt::format(
        "the run needs at least {:.3g} steps (end_time = {} s at dt = {:.3g} s, the {} bound at t = 0); "
        "more than {:.0e} is taken for a mistake",
        e.steps_min, cfg.end_time, e.dt0, e.dt0_bound, absurd_steps);
  if (!(e.wall_s_min <= absurd_wall_s))
    return fmt::format(
        "the run needs at least {:.3g} s ({:.3g} days) of wall time on {} thread(s) at the sound bound; "
        "more than {:.0f} days is taken for a mistake",
        e.wall_s_min, e.wall_s_min / 86400, e.threads, absurd_wall_s / 86400);
  if (!(e.compression <= absurd_compression))
    return fmt::format(
        "the motion's peak tank acceleration, about {:.3g} m/s^2 ({:.3g} g), compresses the liquid at rest "
        "by {:.3g}% ((g + a) H / c0^2 with c0 = {} m/s); more than {:.0f}% is taken for a mistake "
        "(a weakly compressible run needs < 1%)",
        e.peak_tank_acceleration, e.peak_tank_acceleration / cfg.scheme.gravity, 100 * e.compression, cfg.scheme.c0,
        100 * absurd_compression);
  return {};
}

template RunEstimate estimate_run<2>(const Config&, int);
template RunEstimate estimate_run<3>(const Config&, int);

} // namespace sloshsph

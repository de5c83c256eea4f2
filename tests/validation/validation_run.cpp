// validation_run: runs a 2D case file from an analytic initial velocity field, and writes the same
// run folder as `sloshsph run` (time series, snapshots, summary.md, case.toml, derived.toml).
// Used by tools/validate.py: the case file cannot express an initial velocity (docs/validation.md).
//
//   validation_run CASE.toml --init standing_wave --amplitude A [--mode n] [options]
//   validation_run CASE.toml --init taylor_green --velocity U [options]
//   options: [--set key=value]... [--output DIR] [--threads N]
//
// standing_wave: the potential flow of mode n of the layer of depth H = fill.height in a tank of
// length L = tank.length, at the instant of zero elevation (flat surface, all energy kinetic):
//   phi = A_phi cos(k x) cosh(k z),  k = n pi / L,  A_phi = a omega / (k sinh(k H)),
//   omega^2 = g k tanh(k H),         u = grad phi,
// so that the surface elevation then grows as eta = a cos(k x) sin(omega t). It is tangent to
// the walls x = 0, L and z = 0, which free-slip mirror walls continue exactly.
//
// taylor_green: the vortex of the square box [0, L]^2 (L = tank.length), k = 2 pi / L,
//   u = U sin(k x) cos(k z),  w = -U cos(k x) sin(k z),  p = rho0 U^2 / 4 (cos(2 k x) + cos(2 k z)),
// the pressure set through the density of the linear state equation, rho = rho0 + p / c0^2;
// E_K decays as exp(-16 pi^2 t U / (L Re)), Re = U L / nu.
#include "io/case_file.hpp"
#include "run/output.hpp"
#include "run/simulation.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <exception>
#include <numbers>
#include <optional>

int main(int argc, char** argv) {
  using namespace sloshsph;
  CLI::App app{"sloshsph run from an analytic initial velocity field (validation)"};
  std::string case_path, output;
  std::vector<std::string> overrides;
  int threads = 0, mode = 1;
  double amplitude = 0, velocity = 0;
  std::string init;
  app.add_option("case", case_path, "TOML case file (dim = 2)")->required()->check(CLI::ExistingFile);
  app.add_option("--init", init, "initial field")->required()->check(CLI::IsMember({"standing_wave", "taylor_green"}));
  app.add_option("--amplitude,-a", amplitude, "standing_wave: amplitude a, m (elevation eta = a cos(k x) sin(omega t))");
  app.add_option("--velocity,-U", velocity, "taylor_green: velocity amplitude U, m/s");
  app.add_option("--mode,-n", mode, "mode number n, k = n pi / L (default 1)");
  app.add_option("--set,-s", overrides, "override a case key (repeatable)");
  app.add_option("--output,-o", output, "output folder (default: output.directory of the case)");
  app.add_option("--threads,-t", threads, "OpenMP threads");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!output.empty()) overrides.push_back("output.directory=\"" + output + "\"");
    Config cfg = load_case(case_path, overrides);
    if (cfg.dim != 2) throw std::runtime_error("validation_run: the case must be 2D");
    if (threads > 0) cfg.threads = threads;
    if (cfg.threads > 0) omp_set_num_threads(cfg.threads);
    const double L = cfg.tank.length, H = cfg.fill.height, g = cfg.scheme.gravity;
    Simulation<2> sim(cfg);
    std::string what;
    if (init == "standing_wave") {
      const double k = mode * std::numbers::pi / L;
      const double omega = std::sqrt(g * k * std::tanh(k * H));
      const double A_phi = amplitude * omega / (k * std::sinh(k * H));
      sim.set_initial_velocity([&](const Vec<2>& r) {
        return Vec<2>(-A_phi * k * std::sin(k * r[0]) * std::cosh(k * r[1]),
                      A_phi * k * std::cos(k * r[0]) * std::sinh(k * r[1]));
      });
      what = fmt::format("standing wave a = {:g} m, k = {:.6g} 1/m, omega = {:.6g} rad/s, T = {:.6g} s, "
                         "energy decay 4 nu k^2 = {:.6g} 1/s", amplitude, k, omega, 2 * std::numbers::pi / omega,
                         4 * cfg.fluid.nu * k * k);
    } else {
      const double k = 2 * std::numbers::pi / L, rho0 = cfg.fluid.rho0, c0 = cfg.scheme.c0;
      auto& P = sim.particles();
      for (std::size_t i = 0; i < P.n_owned; ++i) {
        const auto& r = P.r[i];
        const double p = rho0 * velocity * velocity / 4 * (std::cos(2 * k * r[0]) + std::cos(2 * k * r[1]));
        P.rho[i] = rho0 + p / (c0 * c0);
      }
      sim.set_initial_velocity([&](const Vec<2>& r) {
        return Vec<2>(velocity * std::sin(k * r[0]) * std::cos(k * r[1]),
                      -velocity * std::cos(k * r[0]) * std::sin(k * r[1]));
      });
      what = fmt::format("Taylor-Green U = {:g} m/s, Re = {:.6g}, E_K decay 16 pi^2 nu / L^2 = {:.6g} 1/s", velocity,
                         velocity * L / cfg.fluid.nu, 16 * std::numbers::pi * std::numbers::pi * cfg.fluid.nu / (L * L));
    }
    RunOutput<2> out(sim, stderr);
    fmt::print(stderr, "validation_run: {} (N = {}, {} particles, {} threads), {} -> {}\n", cfg.name, cfg.N,
               sim.particles().n_owned, omp_get_max_threads(), what, out.directory());
    std::optional<BudgetRow> last_row;
    try {
      sim.run([&](const Observation<2>& obs) {
        out.observe(obs);
        last_row = obs.budget;
      });
    } catch (const NonFiniteError& e) {
      const StageReport rep;
      const TankState tank = sim.motion().at(sim.time());
      const StepSize st;
      const Observation<2> obs{sim.time(), sim.steps(), sim.particles(), rep, tank, st, last_row.value_or(BudgetRow{})};
      out.snapshot(obs);
      out.finish(obs, fmt::format("failed at step {}: {}", sim.steps(), e.what()));
      fmt::print(stderr, "\nerror: {}\n", e.what());
      return 3;
    }
    const TankState tank = sim.motion().at(sim.time());
    const StepSize st = sim.step_size();
    out.finish(Observation<2>{sim.time(), sim.steps(), sim.particles(), sim.report(), tank, st, *last_row}, "completed");
    fmt::print(stderr, "results in {}\n", out.directory());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}

// sloshsph command line: run a case, or describe it without running.
#include "io/case_file.hpp"
#include "run/output.hpp"
#include "run/simulation.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <exception>

namespace {

using namespace sloshsph;

// Exit codes: 0 done, 1 bad input, 2 runtime failure, 3 non-finite value.
template <int Dim> int run_case(const Config& cfg, long max_steps) {
  Simulation<Dim> sim(cfg);
  RunOutput<Dim> out(sim);
  fmt::print(stderr, "sloshsph: {} ({}D, N = {}, {} fluid particles, {} threads) -> {}\n", cfg.name, Dim, cfg.N,
             sim.particles().n_owned, omp_get_max_threads(), out.directory());
  fmt::print(stderr, "motion: {}\n", sim.motion().describe());
  std::optional<BudgetRow> last_row;
  try {
    sim.run([&](const Observation<Dim>& obs) {
      out.observe(obs);
      last_row = obs.budget;
    }, max_steps);
  } catch (const NonFiniteError& e) {
    fmt::print(stderr, "\nerror: at step {} (t = {:.6g} s): {}\n", sim.steps(), sim.time(), e.what());
    // Keep what is needed to inspect it: the offending state as a last snapshot, and the summary.
    const StageReport rep;
    const TankState tank = sim.motion().at(sim.time());
    const StepSize st;
    const BudgetRow row = last_row.value_or(BudgetRow{});
    const Observation<Dim> obs{sim.time(), sim.steps(), sim.particles(), rep, tank, st, row};
    out.snapshot(obs);
    out.finish(obs, fmt::format("failed at step {}: {}", sim.steps(), e.what()));
    fmt::print(stderr, "the state at failure is the last snapshot in {}/snapshots\n", out.directory());
    return 3;
  }
  const TankState tank = sim.motion().at(sim.time());
  const StepSize st = sim.step_size();
  out.finish(Observation<Dim>{sim.time(), sim.steps(), sim.particles(), sim.report(), tank, st, *last_row}, "completed");
  fmt::print(stderr, "results in {}\n", out.directory());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"sloshsph: δ-LES-SPH simulation of liquid in a vertically shaken rectangular tank"};
  app.require_subcommand(1);
  std::string case_path;
  std::vector<std::string> overrides;
  int threads = 0;
  long max_steps = 0;
  std::string output;
  auto* run = app.add_subcommand("run", "run a case");
  run->add_option("case", case_path, "TOML case file")->required()->check(CLI::ExistingFile);
  run->add_option("--set,-s", overrides, "override a case key, e.g. --set resolution.N=33 (repeatable)");
  run->add_option("--threads,-t", threads, "OpenMP threads (default: case file, else all cores)");
  run->add_option("--max-steps", max_steps, "stop after this many steps (testing)");
  run->add_option("--output,-o", output, "output folder (default: output.directory of the case)");
  CLI11_PARSE(app, argc, argv);

  Config cfg;
  try {
    if (!output.empty()) overrides.push_back("output.directory=\"" + output + "\"");
    cfg = load_case(case_path, overrides);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  if (threads > 0) cfg.threads = threads;
  if (cfg.threads > 0) omp_set_num_threads(cfg.threads);
  try {
    return cfg.dim == 3 ? run_case<3>(cfg, max_steps) : run_case<2>(cfg, max_steps);
  } catch (const std::exception& e) {
    fmt::print(stderr, "\nerror: {}\n", e.what());
    return 2;
  }
}

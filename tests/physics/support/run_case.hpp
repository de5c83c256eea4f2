#pragma once
// Runs a case of cases/ in-process and hands every observation to a callback.
#include "io/case_file.hpp"
#include "run/simulation.hpp"

#include <functional>
#include <string>
#include <vector>

namespace sloshsph::test_support {

inline Config test_case(const std::string& relative, const std::vector<std::string>& overrides = {}) {
  return load_case(std::string(SLOSHSPH_SOURCE_DIR) + "/" + relative, overrides);
}

// Bottom pressure extrapolated from the first particle layer: mean of p + rho0 |g_eff| z over the
// layer z < dr, away from the lateral walls (more than l from them).
template <int Dim> double bottom_pressure(const Simulation<Dim>& sim, double g_eff) {
  const Config& cfg = sim.config();
  const auto& P = sim.particles();
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const auto& r = P.r[i];
    bool interior = r[Dim - 1] < cfg.dr();
    interior = interior && r[0] > cfg.l() && r[0] < cfg.tank.length - cfg.l();
    if constexpr (Dim == 3) interior = interior && r[1] > cfg.l() && r[1] < cfg.tank.width - cfg.l();
    if (!interior) continue;
    sum += P.p[i] + cfg.fluid.rho0 * g_eff * r[Dim - 1];
    ++n;
  }
  return n > 0 ? sum / n : NAN;
}

} // namespace sloshsph::test_support

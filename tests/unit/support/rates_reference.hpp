#pragma once
// The double reference of the pair kernels for the unit tests: the kernels' own term types
// (scheme/terms/rates_terms.hpp, gradient_terms.hpp) with Real = double, on what they read of i,
// of the pair (i, j) and of the run, here from the particles themselves, without walls (the
// inviscid velocity is the velocity).
#include "core/config.hpp"
#include "core/types.hpp"
#include "particles/particles.hpp"
#include "scheme/delta_les_sph.hpp"
#include "scheme/terms/gradient_terms.hpp"
#include "scheme/terms/rates_terms.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace sloshsph::test {

template <int Dim> terms::Row<Dim, double> row_of(const Config& cfg, const DeltaLesSph<Dim>& scheme,
                                                  const Particles<Dim>& P, std::size_t i) {
  terms::Row<Dim, double> row{};
  for (int a = 0; a < Dim; ++a) {
    row.u[a] = P.u[i][a];
    row.du[a] = P.du[i][a];
    row.grad_rho[a] = P.grad_rho[i][a];
  }
  row.rho = P.rho[i];
  row.inv_rho = 1.0 / P.rho[i];
  row.p = P.p[i];
  row.mu_T = scheme.mu_T(P.normD[i]);
  row.nu_d = std::pow(cfg.scheme.C_delta * cfg.l(), 2) * P.normD[i];
  return row;
}
template <int Dim> terms::Pair<Dim, double> pair_of(const Config& cfg, const DeltaLesSph<Dim>& scheme,
                                                    const Particles<Dim>& P, std::size_t i, std::size_t j) {
  terms::Pair<Dim, double> q{};
  const Vec<Dim> r_ji = P.r[j] - P.r[i];
  const double r2 = r_ji.squaredNorm(), r = std::sqrt(r2);
  const Vec<Dim> gW = scheme.kernel().grad(r_ji, r);
  // Within the support, as the kernels' walk decides (neighbours/support_row.hpp); the list's skin
  // shell has F = 0 and is not a neighbour of the maxima.
  q.in = r2 >= 1e-18 * cfg.dr() * cfg.dr() && r2 < cfg.l() * cfg.l();
  q.q = r / scheme.kernel().h();
  q.t = std::max(1.0 - 0.5 * q.q, 0.0);
  for (int a = 0; a < Dim; ++a) {
    q.r[a] = r_ji[a];
    q.gW[a] = gW[a];
    q.u[a] = q.u_inv[a] = P.u[j][a];
    q.du[a] = P.du[j][a];
    q.grad_rho[a] = P.grad_rho[j][a];
  }
  q.F = scheme.kernel().F(r);
  q.inv_r2 = 1.0 / r2;
  q.V = P.V[j];
  q.drho = P.rho[j] - P.rho[i];
  q.p = P.p[j];
  q.mu_T = scheme.mu_T(P.normD[j]);
  q.nu_d = std::pow(cfg.scheme.C_delta * cfg.l(), 2) * P.normD[j];
  return q;
}
// ale_difference: the diagnostic difference form of div(rho du) (scheme.ale_divergence).
inline terms::Constants<double> constants_of(const Config& cfg, bool ale_difference = false) {
  return {.K = cfg.K(),
          .mu = cfg.mu(),
          .rho0 = cfg.fluid.rho0,
          .delta_max = cfg.delta_max(),
          .mu_T_max = cfg.mu_T_max(),
          .ale_self = ale_difference ? 0.0 : 2.0};
}

template <int Dim>
terms::GradientConstants<double> gradient_constants_of(const Config& cfg, const DeltaLesSph<Dim>& scheme) {
  return {.W_ratio = scheme.kernel().W(0.0) / scheme.kernel().W(cfg.dr()),
          .R = cfg.scheme.R_shift,
          .n_shift = cfg.scheme.n_shift};
}

} // namespace sloshsph::test

#pragma once
// The terms of the rates pass, eqs. (5), (6), (8), each a type (scheme/terms/term_list.hpp): its
// pair value, written as the kernel computes it, how it is summed over a row, and the powers it
// feeds. Notation (docs/scheme.md, section 1): i is updated, j is the neighbour, x_ji = x_j - x_i,
// gradW = grad_i W_ij = F x_ji (points from i towards j), V_j = m_j / rho_j. Instantiated with the
// pair precision in the kernels (scheme/pair_kernels.ipp) and with double in the tests, the
// reference they are held to: the same formulas, operation by operation.
#include "scheme/terms/term_list.hpp"

#include <algorithm>
#include <type_traits>

namespace sloshsph::terms {

// 2ab / (a + b), zero when both are zero (eqs. 6 and 8).
template <class Real> SLOSHSPH_TERM_FN Real harmonic_mean(Real a, Real b) {
  const Real s = a + b;
  // Divided unconditionally (by 1 where s = 0), then selected: a division under a condition is
  // control flow that only masked vector units (AVX-512) can vectorise.
  const Real h = Real(2) * a * b / (s > Real(0) ? s : Real(1));
  return s > Real(0) ? h : Real(0);
}

// (5) continuity, Lagrangian part: -rho_i (u_j - u_i) . gradW V_j, with the velocity the inviscid
// terms see. Its power e_i drho is the compression of E_C that the pressure force's work balances.
template <int Dim, class Real> struct LagrangianContinuity {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::split, force_sum = Sum::none;
  static constexpr std::array<Feed, 2> feeds{
      {{P_inviscid_fluid, Part::drho_fluid}, {P_wall_pressure, Part::drho_wall}}};
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>&, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    Real uinv_gW = Real(0.0);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) uinv_gW = uinv_gW + (j.u_inv[a] - i.u[a]) * j.gW[a];
    v.drho = -i.rho * uinv_gW * j.V;
    return v;
  }
};

// (5) momentum, pressure part: -(p_i + p_j) gradW V_j; on the wall pairs, the wall's pressure
// (P_wall_pressure, and the load on the tank).
template <int Dim, class Real> struct PressureForce {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::none, force_sum = Sum::split;
  static constexpr std::array<Feed, 2> feeds{
      {{P_inviscid_fluid, Part::force_fluid}, {P_wall_pressure, Part::force_wall}}};
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>&, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    const Real pV = -(i.p + j.p) * j.V;
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) v.f[a] = pV * j.gW[a];
    return v;
  }
};

// (5) ALE (shifting) parts: continuity [-rho_i du_ji + rho_j du_j + rho_i du_i] . gradW V_j,
// written as [(rho_j - rho_i) du_j + ale_self rho_i du_i] . gradW V_j (ale_self = 2; 0 for the
// diagnostic difference form rho_j du_j - rho_i du_i of div(rho du)); momentum
// rho0 (u_j (du_j . gradW) + u_i (du_i . gradW)) V_j with the inviscid u_j. Their power is P(du),
// with the potential energy the particles move by du (add_particle_powers).
template <int Dim, class Real> struct AleShifting {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::all, force_sum = Sum::split;
  static constexpr std::array<Feed, 3> feeds{
      {{P_shifting, Part::force}, {P_shifting, Part::drho}, {P_shift_mass, Part::drho}}};
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    Real du_j_gW = Real(0.0), du_i_gW = Real(0.0);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) {
      du_j_gW = du_j_gW + j.du[a] * j.gW[a];
      du_i_gW = du_i_gW + i.du[a] * j.gW[a];
    }
    v.drho = (j.drho * du_j_gW + k.ale_self * i.rho * du_i_gW) * j.V;
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) v.f[a] = k.rho0 * j.V * (j.u_inv[a] * du_j_gW + i.u[a] * du_i_gW);
    return v;
  }
  // Particles moving with u + du change E_P = sum m g z by m g dw as well (part of P(du)); after
  // the powers' V_i.
  static void add_particle_powers(double m_i, double g, double dw_i, PowerArray& w) {
    w[P_shifting] += m_i * g * dw_i;
    w[P_shift_potential] = m_i * g * dw_i;
  }
};

// (6) density diffusion: delta_ij psi_ji . gradW V_j with
// psi_ji = 2 [(rho_j - rho_i) - 1/2 (<grad rho>^L_i + <grad rho>^L_j) . x_ji] x_ji / |x_ji|^2, so
// psi_ji . gradW = 2 jump F; delta_ij the harmonic mean of (C_delta l)^2 ||D||, capped.
template <int Dim, class Real> struct DensityDiffusion {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::all, force_sum = Sum::none;
  static constexpr std::array<Feed, 1> feeds{{{P_diffusion, Part::drho}}};
  SLOSHSPH_TERM_FN static Real delta(const Constants<Real>& k, const Row<Dim, Real>& i, const Pair<Dim, Real>& j) {
    return std::min(harmonic_mean(i.nu_d, j.nu_d), k.delta_max);
  }
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    Real gr_r = Real(0.0);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) gr_r = gr_r + (i.grad_rho[a] + j.grad_rho[a]) * j.r[a];
    const Real jump = j.drho - Real(0.5) * gr_r;
    v.drho = delta(k, i, j) * Real(2.0) * jump * j.F * j.V;
    return v;
  }
  // Its coefficient in the stiffness (TermList::stiffness), m^2/s.
  SLOSHSPH_TERM_FN static Real diffusivity(const Constants<Real>& k, const Row<Dim, Real>& i,
                                           const Pair<Dim, Real>& j) {
    return Real(2.0) * delta(k, i, j);
  }
};

// (8) viscous force, one viscosity: K visc pi_ij gradW V_j, pi_ij = u_ji . x_ji / |x_ji|^2, with
// the velocity the viscous terms see. Its power, summed symmetrically, is <= 0 pair by pair (13).
template <int Dim, class Real> SLOSHSPH_TERM_FN Real viscous_pi_V(const Row<Dim, Real>& i, const Pair<Dim, Real>& j) {
  Real uji_r = Real(0.0);
#pragma GCC unroll 3
  for (int a = 0; a < Dim; ++a) uji_r = uji_r + (j.u[a] - i.u[a]) * j.r[a];
  return uji_r * j.inv_r2 * j.V; // pi_ij V_j
}

// (8) with the dynamic viscosity mu: P_V (and its wall pairs, P_viscous_wall).
template <int Dim, class Real> struct ViscousForce {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::none, force_sum = Sum::split;
  static constexpr std::array<Feed, 2> feeds{{{P_viscous, Part::force}, {P_viscous_wall, Part::force_wall}}};
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    const Real cv = k.K * k.mu * viscous_pi_V(i, j);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) v.f[a] = cv * j.gW[a];
    return v;
  }
  // Its viscosity in the stiffness (TermList::stiffness), Pa s.
  SLOSHSPH_TERM_FN static Real viscosity(const Constants<Real>& k, const Row<Dim, Real>&, const Pair<Dim, Real>&) {
    return k.mu;
  }
};

// (8) with the sub-grid viscosity mu^T_ij, the harmonic mean of mu^T_i and mu^T_j, capped:
// P_V^turb (and its wall pairs, P_viscous_wall).
template <int Dim, class Real> struct SubgridViscousForce {
  static constexpr int dim = Dim;
  static constexpr Sum drho_sum = Sum::none, force_sum = Sum::split;
  static constexpr std::array<Feed, 2> feeds{{{P_turbulent, Part::force}, {P_viscous_wall, Part::force_wall}}};
  SLOSHSPH_TERM_FN static PairValue<Dim, Real> pair(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                    const Pair<Dim, Real>& j) {
    PairValue<Dim, Real> v{};
    const Real ct = k.K * viscosity(k, i, j) * viscous_pi_V(i, j);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) v.f[a] = ct * j.gW[a];
    return v;
  }
  SLOSHSPH_TERM_FN static Real viscosity(const Constants<Real>& k, const Row<Dim, Real>& i, const Pair<Dim, Real>& j) {
    return std::min(harmonic_mean(i.mu_T, j.mu_T), k.mu_T_max);
  }
};

// The rates pass's terms, in the order of their sums: drho/dt = (continuity) + ALE + diffusion,
// f = pressure + ALE + mu + mu^T. Diffusion and shifting off are Off<...>: chosen once per call.
template <int Dim, class Real, bool Diffusion, bool Shifting> using RatesTerms =
    TermList<Dim, Real, LagrangianContinuity<Dim, Real>, PressureForce<Dim, Real>,
             std::conditional_t<Shifting, AleShifting<Dim, Real>, Off<AleShifting<Dim, Real>>>,
             std::conditional_t<Diffusion, DensityDiffusion<Dim, Real>, Off<DensityDiffusion<Dim, Real>>>,
             ViscousForce<Dim, Real>, SubgridViscousForce<Dim, Real>>;

} // namespace sloshsph::terms

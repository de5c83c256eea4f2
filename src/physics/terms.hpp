#pragma once
// The per-pair formulas of the δ-LES-SPH scheme: pure functions, no loops, no I/O. The state
// equation and e_C serve the scheme; the pair terms are the double-precision reference, written as
// the paper writes them, that the tests hold the vectorised kernels (scheme/pair_kernels.ipp) to.
// Notation (docs/scheme.md, section 1): i is updated, j is the neighbour, x_ji = x_j - x_i,
// gradW = grad_i W_ij (points from i towards j), V_j = m_j / rho_j.
// Each function returns the pair's contribution to a sum over j; the caller multiplies by V_i
// (or m_i / rho_i) to form powers from the same numbers.
#include "core/types.hpp"

#include <algorithm>
#include <cmath>

namespace sloshsph::terms {

// Harmonic mean 2ab/(a+b), zero when both are zero (eqs. 6 and 8).
inline double harmonic_mean(double a, double b) {
  const double s = a + b;
  return s > 0.0 ? 2.0 * a * b / s : 0.0;
}

// Linear state equation (3): p = c0^2 (rho - rho0), cut at p_min (scheme.min_pressure, a
// diagnostic; -inf = the paper's (3) unchanged).
inline double pressure(double rho, double rho0, double c0, double p_min) {
  return std::max(c0 * c0 * (rho - rho0), p_min);
}

// Elastic energy per unit mass of (12) for that state equation: e_C = integral from rho0 to rho
// of p / rho'^2, zero at rho0. Below rho_c = rho0 + p_min / c0^2 the pressure is p_min.
inline double elastic_energy(double rho, double rho0, double c0, double p_min) {
  const double c2 = c0 * c0, rho_c = rho0 + p_min / c2;
  if (rho >= rho_c) return c2 * (std::log(rho / rho0) + rho0 / rho - 1.0);
  return c2 * (std::log(rho_c / rho0) + rho0 / rho_c - 1.0) + p_min * (1.0 / rho_c - 1.0 / rho);
}

// Continuity (5), split into the Lagrangian part -rho_i u_ji . gradW V_j and the ALE (shifting)
// part [-rho_i du_ji + rho_j du_j + rho_i du_i] . gradW V_j; with difference = true (a diagnostic,
// scheme.ale_divergence) the div(rho du) in it is rho_j du_j - rho_i du_i instead.
struct ContinuityPair {
  double convective;
  double ale;
};
template <int Dim> inline ContinuityPair continuity(double rho_i, double rho_j, const Vec<Dim>& u_ji,
                                                    const Vec<Dim>& du_i, const Vec<Dim>& du_j, const Vec<Dim>& gradW,
                                                    double V_j, bool difference = false) {
  const Vec<Dim> du_ji = du_j - du_i;
  const double ale = difference ? (-rho_i * du_ji + rho_j * du_j - rho_i * du_i).dot(gradW) * V_j
                                : (-rho_i * du_ji + rho_j * du_j + rho_i * du_i).dot(gradW) * V_j;
  return {-rho_i * u_ji.dot(gradW) * V_j, ale};
}

// Density diffusion (6): delta_ij psi_ji . gradW V_j with
// psi_ji = 2 [(rho_j - rho_i) - 1/2 (<grad rho>^L_i + <grad rho>^L_j) . r_ji] r_ji / |r_ji|^2.
template <int Dim> inline double density_diffusion(double delta_ij, double rho_i, double rho_j,
                                                   const Vec<Dim>& grad_rho_i, const Vec<Dim>& grad_rho_j,
                                                   const Vec<Dim>& r_ji, double r2, const Vec<Dim>& gradW, double V_j) {
  const double jump = (rho_j - rho_i) - 0.5 * (grad_rho_i + grad_rho_j).dot(r_ji);
  return delta_ij * 2.0 * jump * r_ji.dot(gradW) / r2 * V_j;
}

// Pressure part of the momentum equation (5): -(p_j + p_i) gradW V_j.
template <int Dim> inline Vec<Dim> pressure_force(double p_i, double p_j, const Vec<Dim>& gradW, double V_j) {
  return -(p_i + p_j) * V_j * gradW;
}

// ALE part of the momentum equation (5): rho0 (u_j (du_j . gradW) + u_i (du_i . gradW)) V_j.
template <int Dim> inline Vec<Dim> ale_momentum(double rho0, const Vec<Dim>& u_i, const Vec<Dim>& u_j,
                                                const Vec<Dim>& du_i, const Vec<Dim>& du_j, const Vec<Dim>& gradW,
                                                double V_j) {
  return rho0 * V_j * (u_j * du_j.dot(gradW) + u_i * du_i.dot(gradW));
}

// Viscous force (8) for one viscosity: K visc pi_ij gradW V_j, pi_ij = u_ij . r_ij / |r_ij|^2
// (= u_ji . r_ji / r^2). Its power, summed symmetrically, is <= 0 pair by pair (eq. 13).
template <int Dim> inline Vec<Dim> viscous_force(double K, double visc, const Vec<Dim>& u_ji, const Vec<Dim>& r_ji,
                                                 double r2, const Vec<Dim>& gradW, double V_j) {
  return (K * visc * u_ji.dot(r_ji) / r2 * V_j) * gradW;
}

// Shifting sum of (9): [1 + R (W_ij / W(dr))^n] gradW V_j.
template <int Dim>
inline Vec<Dim> shifting_sum(double W_ij, double W_dr, double R, double n, const Vec<Dim>& gradW, double V_j) {
  const double x = W_ij / W_dr;
  const double xn = n == 4.0 ? (x * x) * (x * x) : std::pow(x, n); // n = 4 (paper) without pow
  return (1.0 + R * xn) * V_j * gradW;
}

} // namespace sloshsph::terms

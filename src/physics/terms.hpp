#pragma once
// The per-particle formulas of the δ-LES-SPH scheme: the state equation (3) and e_C (12), pure
// functions. The pair terms of (5)-(9) are types in scheme/terms/ (rates_terms.hpp,
// gradient_terms.hpp), written once for the kernels (float or double) and for the tests' double
// reference.
#include <algorithm>
#include <cmath>

namespace sloshsph::terms {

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

} // namespace sloshsph::terms

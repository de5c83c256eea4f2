#pragma once
// The pair arithmetic of the gradient pass (7), (9) and of the rates pass (5), (6), (8) (their
// terms: scheme/terms/gradient_terms.hpp, rates_terms.hpp), in single precision and vectorised
// across neighbours (docs/performance.md, "The pair kernels"), one row loop for both passes. What
// they read of every particle (owned and ghosts) is a float copy made once per stage, field by
// field (PairFields, filled in two steps: the state before the gradient pass, the gradients and du
// before the rates pass); positions are differenced in double and then rounded. Each row's sums
// are kept per lane (16 lanes, the row's k-th neighbour within the support in lane k mod 16) and
// summed over the lanes in double, in lane order, so the result is the same bits whatever
// instruction set runs it: the kernel is compiled once per instruction set (pair_kernels_<isa>.cpp,
// no FMA contraction) and chosen at run time (isa.hpp).
// Plain arrays only: no Eigen, no virtual calls, nothing a device kernel could not take.
#include "neighbours/support_row.hpp"
#include "scheme/terms/gradient_terms.hpp"
#include "scheme/terms/rates_terms.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace sloshsph {

// Lanes of a row in the pair kernels: the row's k-th pair within the support sums into lane k mod 16.
inline constexpr int pair_lanes = 16;

// Pointers into the per-stage float copies (PairInputs owns them); index = particle.
template <int Dim, class Real> struct PairFields {
  const double* r = nullptr;   // m, positions, Dim per particle (the particles' own array)
  const double* rho = nullptr; // kg/m^3 (the particles' own array; read for i only)
  const Real* u[Dim]{};        // m/s, the velocity the viscous terms see (a ghost's wall condition)
  const Real* u_inv[Dim]{};    // m/s, the velocity the inviscid terms see (a wall ghost's free-slip image)
  const Real* du[Dim]{};       // m/s, shifting velocity (9)
  const Real* grad_rho[Dim]{};
  const Real* rho_dev = nullptr;          // kg/m^3, rho - rho0 (differences of nearby densities keep their digits)
  const Real* p = nullptr;                // Pa
  const Real* V = nullptr;                // m^3
  const Real* mu_T = nullptr;             // Pa s, capped mu^T of (8); 0 without LES
  const Real* nu_d = nullptr;             // m^2/s, (C_delta l)^2 ||D|| of (6)
  const Real* wall = nullptr;             // 1 for a wall image (mirrored on an axis), 0 for fluid and periodic images
  const PlateView<Dim>* plates = nullptr; // the tank's opaque plates (none: null), SupportRow's test
};

// A kernel's constants, rounded to the pair precision once: the kernel's and those its terms read.
template <class Real, class TermConstants> struct KernelConstants {
  Real inv_h, c_F;       // 1/h and 5 a_n / h^2: F(r) = c_F (1 - r / (2 h))^3 (kernel/wendland.hpp)
  double l2_d, r2_min_d; // m^2: the support squared; pairs closer than sqrt(r2_min) are skipped
  TermConstants terms;   // terms::Constants (rates), terms::GradientConstants (gradient)
};
template <class Real> using RatesKernelConstants = KernelConstants<Real, terms::Constants<Real>>;
template <class Real> using GradientKernelConstants = KernelConstants<Real, terms::GradientConstants<Real>>;
static_assert(std::is_trivially_copyable_v<GradientKernelConstants<float>> &&
              std::is_trivially_copyable_v<GradientKernelConstants<double>> &&
              std::is_trivially_copyable_v<RatesKernelConstants<float>> &&
              std::is_trivially_copyable_v<RatesKernelConstants<double>>);

// The rows of particles [i0, i1) of the neighbour list (offsets, rows: NeighbourList) into
// out[0, i1 - i0): each row's sums of the terms of Terms, a list of either pass
// (terms::GradientTerms, terms::RatesTerms), fluid and wall pairs apart where a rates term says so
// (scheme/terms/term_list.hpp). One row loop serves both.
template <class Terms>
using PairRowsFn = void (*)(const PairFields<Terms::dim, typename Terms::Real>& f,
                            const KernelConstants<typename Terms::Real, typename Terms::TermConstants>& k,
                            const std::size_t* offsets, const std::uint8_t* rows, std::size_t i0, std::size_t i1,
                            typename Terms::Sums* out);

// The per-stage copies behind PairFields.
template <int Dim, class Real> struct PairInputs {
  std::vector<Real> u[Dim], u_inv[Dim], du[Dim], grad_rho[Dim];
  std::vector<Real> rho_dev, p, V, mu_T, nu_d, wall;

  template <class Fn> void for_each_array(Fn&& fn) {
    for (int a = 0; a < Dim; ++a) {
      fn(u[a]);
      fn(u_inv[a]);
      fn(du[a]);
      fn(grad_rho[a]);
    }
    for (auto* v : {&rho_dev, &p, &V, &mu_T, &nu_d, &wall}) fn(*v);
  }
  // r and rho: the particles' own double arrays.
  PairFields<Dim, Real> view(const double* r, const double* rho) const {
    PairFields<Dim, Real> f;
    f.r = r;
    f.rho = rho;
    for (int a = 0; a < Dim; ++a) {
      f.u[a] = u[a].data();
      f.u_inv[a] = u_inv[a].data();
      f.du[a] = du[a].data();
      f.grad_rho[a] = grad_rho[a].data();
    }
    f.rho_dev = rho_dev.data();
    f.p = p.data();
    f.V = V.data();
    f.mu_T = mu_T.data();
    f.nu_d = nu_d.data();
    f.wall = wall.data();
    return f;
  }
};

} // namespace sloshsph

#pragma once
// How the terms of the rates pass (scheme/terms/rates_terms.hpp) are put together. A term is a
// type: its pair value (its contribution to drho_i/dt and to the force per unit volume on i, from
// one pair), how that value is summed over a row (Sum: over every pair, or fluid pairs and wall
// pairs apart), and which power categories (diagnostics/powers.hpp) read which part of its sums
// (Feed). A TermList of them is what the rates kernel (scheme/pair_kernels.ipp) sums per pair and
// what the rates pass (scheme/terms/particle_rates.hpp) turns into rates and powers per particle,
// from the same numbers. A term that is off is Off<Term>: no pair value, no sums, no power.
// Plain arrays only (the kernels include this): no Eigen, no virtual calls.
#include "diagnostics/powers.hpp"

#include <array>
#include <cstddef>
#include <type_traits>

// The terms' per-pair functions are inlined into each instruction set's kernel (never one
// out-of-line copy shared by builds for different instruction sets).
#define SLOSHSPH_TERM_FN [[gnu::always_inline]] inline

namespace sloshsph::terms {

// How a term's pair values are summed over a row: not at all, over every pair, or over fluid pairs
// (owned particles and periodic images) and wall pairs (wall images) apart.
enum class Sum { none, all, split };

// A part of a term's row sums.
enum class Part { drho, drho_fluid, drho_wall, force, force_fluid, force_wall };
constexpr bool is_force(Part p) { return p == Part::force || p == Part::force_fluid || p == Part::force_wall; }

// Power category k reads a part of a term's sums: with force parts F and drho parts D feeding it,
// w_k = V_i (u_i . sum F + e_i sum D), e_i = p_i / rho_i: d(E_K)/dt = V_i u_i . f and
// d(E_C)/dt = V_i e_i drho/dt per term (docs/scheme.md, section 6).
struct Feed {
  Power power;
  Part part;
};

// What the terms read of particle i (the same for every pair of its row), in the kernels' precision.
template <int Dim, class Real> struct Row {
  Real u[Dim];        // m/s, the velocity
  Real du[Dim];       // m/s, shifting velocity (9)
  Real grad_rho[Dim]; // kg/m^4, <grad rho>^L_i of (7)
  Real rho, inv_rho;  // kg/m^3, m^3/kg
  Real p;             // Pa
  Real mu_T;          // Pa s, capped mu^T_i of (8)
  Real nu_d;          // m^2/s, (C_delta l)^2 ||D||_i of (6)
};

// One pair (i, j): its geometry and what the terms read of j.
template <int Dim, class Real> struct Pair {
  bool in;            // a neighbour within the support (else a padding lane: F = 0, every term zero)
  Real r[Dim];        // m, x_ji = x_j - x_i
  Real q, t;          // q = r / h and t = max(1 - q / 2, 0) of kernel/wendland.hpp (t = 0 in padding)
  Real F;             // -W'(r)/r = c_F t^3
  Real gW[Dim];       // grad_i W_ij = F x_ji
  Real inv_r2;        // 1/|x_ji|^2
  Real V;             // m^3, V_j
  Real u[Dim];        // m/s, the velocity the viscous terms see (a wall image's wall condition)
  Real u_inv[Dim];    // m/s, the velocity the inviscid terms see (a wall image's free-slip image)
  Real du[Dim];       // m/s
  Real grad_rho[Dim]; // kg/m^4
  Real drho;          // kg/m^3, rho_j - rho_i
  Real p, mu_T, nu_d; // as in Row
};

// The run's constants the terms read.
template <class Real> struct Constants {
  Real K, mu, rho0;         // eq. (8) constant, dynamic viscosity, reference density
  Real delta_max, mu_T_max; // the caps after eq. (8)
  Real ale_self;            // 2 (eq. 5 as written) or 0 (scheme.ale_divergence = "difference")
};

// One pair's value of a term: its contribution to drho_i/dt (kg/m^3/s) and to the force per unit
// volume on i (N/m^3); a term fills what its Sum declares.
template <int Dim, class Real> struct PairValue {
  Real drho;
  Real f[Dim];
};

// Absent: the parts a term does not have. A sum skips them, so that an absent part adds no
// operation (x + 0 is not x for x = -0: the compiler would have to keep it).
struct None {};
SLOSHSPH_TERM_FN None operator+(None, None) { return {}; }
template <class X> SLOSHSPH_TERM_FN X operator+(None, const X& x) { return x; }
template <class X> SLOSHSPH_TERM_FN X operator+(const X& x, None) { return x; }
template <class X> constexpr bool present = !std::is_same_v<X, None>;

// One member of each type, found by its type (terms::get): an aggregate, so that it is left
// uninitialised (a block of row sums) or zeroed (lanes, with {}) as its members would be.
template <class... Ts> struct Each {};
template <class T, class... Rest> struct Each<T, Rest...> {
  [[no_unique_address]] T first;
  [[no_unique_address]] Each<Rest...> rest;
};
template <class X, class T, class... Rest> SLOSHSPH_TERM_FN X& get(Each<T, Rest...>& e) {
  if constexpr (std::is_same_v<X, T>) return e.first;
  else return get<X>(e.rest);
}
template <class X, class T, class... Rest> SLOSHSPH_TERM_FN const X& get(const Each<T, Rest...>& e) {
  if constexpr (std::is_same_v<X, T>) return e.first;
  else return get<X>(e.rest);
}

// A term that is off: no pair value, no sums, no power (Off<Term> keeps the list's types distinct).
template <class Term> struct Off {
  static constexpr int dim = Term::dim;
  static constexpr Sum drho_sum = Sum::none, force_sum = Sum::none; // as a rates term
  static constexpr std::array<Feed, 0> feeds{};
  static constexpr int sums = 0, maxima = 0; // as a gradient term (scheme/terms/gradient_terms.hpp)
};

// A row's sums of one part of a term (double, summed over the lanes in lane order).
template <int N, Sum S> struct ChannelSums {};
template <int N> struct ChannelSums<N, Sum::all> { double all[N]; };
template <int N> struct ChannelSums<N, Sum::split> { double fluid[N], wall[N]; };
template <class Term> struct TermSums {
  [[no_unique_address]] ChannelSums<1, Term::drho_sum> drho;
  [[no_unique_address]] ChannelSums<Term::dim, Term::force_sum> force;
};

// The terms of one pass, in the order their parts are summed (drho/dt, the force, the wall force,
// each power: left to right, so this order is part of the results' bits).
template <int Dim, class R, class... Terms> struct TermList {
  static constexpr int dim = Dim;
  using Real = R;
  using TermConstants = Constants<Real>; // what its terms read of the run
  // One row's sums over its neighbours j, for particle i; not yet multiplied by anything of i's own
  // beyond what each term contains.
  struct Sums {
    Each<TermSums<Terms>...> terms;
    double stiffness; // 1/s, sum F V_j (2 delta_ij + K (mu + mu^T_ij) / rho_i): the diffusion bound
  };

  // The pair's share of the stiffness, the diagonal rate of the explicit diffusion operators (6)
  // and (8) (for dt_d): F V_j (sum of the terms' diffusivities + K (sum of their viscosities) / rho_i).
  SLOSHSPH_TERM_FN static Real stiffness(const Constants<Real>& k, const Row<Dim, Real>& i, const Pair<Dim, Real>& j) {
    const auto d = (None{} + ... + diffusivity_of<Terms>(k, i, j)); // 2 delta_ij of (6)
    const auto v = (None{} + ... + viscosity_of<Terms>(k, i, j));   // mu + mu^T_ij of (8)
    return j.F * j.V * (d + k.K * v * i.inv_rho);
  }

 private:
  template <class T> SLOSHSPH_TERM_FN static auto diffusivity_of(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                                 const Pair<Dim, Real>& j) {
    if constexpr (requires { T::diffusivity(k, i, j); }) return T::diffusivity(k, i, j);
    else return None{};
  }
  template <class T> SLOSHSPH_TERM_FN static auto viscosity_of(const Constants<Real>& k, const Row<Dim, Real>& i,
                                                               const Pair<Dim, Real>& j) {
    if constexpr (requires { T::viscosity(k, i, j); }) return T::viscosity(k, i, j);
    else return None{};
  }
};

} // namespace sloshsph::terms

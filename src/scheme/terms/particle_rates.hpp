#pragma once
// Per particle, from one row's sums of a TermList (scheme/terms/term_list.hpp): drho_i/dt, the
// force per unit volume on i, the part of it the wall pairs exert, and the powers, each the left
// sum, in the list's order, of the parts of the terms that have one (no term adds a zero).
#include "core/types.hpp"
#include "scheme/terms/term_list.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace sloshsph::terms {

// What the powers read of particle i (double).
template <int Dim> struct ParticleState {
  const Vec<Dim>& u; // m/s
  double e;          // J/kg, p_i / rho_i
  double V;          // m^3
  double m;          // kg
  double g;          // m/s^2, gravity
  double dw;         // m/s, the vertical shifting velocity
};

template <int Dim> struct ParticleRates {
  double drho;     // kg/m^3/s
  Vec<Dim> f;      // N/m^3, the force per unit volume on i (without the body force)
  Vec<Dim> f_wall; // N/m^3, its wall pairs' part
  PowerArray w{};  // W, the terms' powers (P_non_inertial is not a pair term: zero here)
};

namespace detail {

// A part of a term's row sums: a double for drho/dt, a vector for the force.
template <Part part, class Term> auto part_of(const TermSums<Term>& s) {
  constexpr int Dim = Term::dim;
  using V = Eigen::Map<const Vec<Dim>>;
  if constexpr (part == Part::drho) {
    if constexpr (Term::drho_sum == Sum::split) return s.drho.fluid[0] + s.drho.wall[0];
    else if constexpr (Term::drho_sum == Sum::all) return s.drho.all[0];
    else return None{};
  } else if constexpr (part == Part::drho_fluid || part == Part::drho_wall) {
    static_assert(Term::drho_sum == Sum::split, "fluid and wall parts need a split sum");
    return part == Part::drho_fluid ? s.drho.fluid[0] : s.drho.wall[0];
  } else if constexpr (part == Part::force) {
    if constexpr (Term::force_sum == Sum::split) return Vec<Dim>(V(s.force.fluid) + V(s.force.wall));
    else if constexpr (Term::force_sum == Sum::all) return Vec<Dim>(V(s.force.all));
    else return None{};
  } else if constexpr (part == Part::force_wall) {
    if constexpr (Term::force_sum == Sum::split) return Vec<Dim>(V(s.force.wall));
    else return None{};
  } else {
    static_assert(Term::force_sum == Sum::split, "fluid and wall parts need a split sum");
    return Vec<Dim>(V(s.force.fluid));
  }
}

// The sum of Term's parts that feed power k (force parts or drho parts), or None.
template <std::size_t k, bool Force, class Term, std::size_t n> auto feed_part(const TermSums<Term>& s) {
  constexpr Feed f = Term::feeds[n];
  if constexpr (f.power == k && is_force(f.part) == Force) return part_of<f.part, Term>(s);
  else return None{};
}
template <class X> auto plain(const X& x) {
  if constexpr (std::is_base_of_v<Eigen::MatrixBase<X>, X>) return typename X::PlainObject(x);
  else return x;
}
template <std::size_t k, bool Force, class Term> auto feed_parts(const TermSums<Term>& s) {
  return [&]<std::size_t... n>(std::index_sequence<n...>) {
    return plain((None{} + ... + feed_part<k, Force, Term, n>(s)));
  }
  (std::make_index_sequence<Term::feeds.size()>{});
}

template <class X> auto dot(const Vec<X::RowsAtCompileTime>& u, const X& F) { return u.dot(F); }
template <int Dim> None dot(const Vec<Dim>&, None) { return {}; }
inline double times(double e, double D) { return e * D; }
inline None times(double, None) { return {}; }

// w_k = u_i . (its force parts) + e_i (its drho parts), where some term feeds it.
template <std::size_t k, int Dim, class... Terms, class Sums>
void power(const Sums& q, const ParticleState<Dim>& p, PowerArray& w) {
  // One expression: the sum of force parts may be an Eigen expression of temporaries.
  const auto wk = dot(p.u, (None{} + ... + feed_parts<k, true, Terms>(get<TermSums<Terms>>(q.terms)))) +
                  times(p.e, (None{} + ... + feed_parts<k, false, Terms>(get<TermSums<Terms>>(q.terms))));
  if constexpr (present<std::decay_t<decltype(wk)>>) w[k] = wk;
}
template <int Dim, class... Terms, class Sums, std::size_t... k>
void powers(const Sums& q, const ParticleState<Dim>& p, PowerArray& w, std::index_sequence<k...>) {
  (power<k, Dim, Terms...>(q, p, w), ...);
}

template <class Term, int Dim> void add_particle_powers(const ParticleState<Dim>& p, PowerArray& w) {
  if constexpr (requires { Term::add_particle_powers(p.m, p.g, p.dw, w); })
    Term::add_particle_powers(p.m, p.g, p.dw, w);
}

} // namespace detail

// The rates and powers of particle i from its row's sums q, for a list TermList<Dim, Real, Terms...>.
template <int Dim, class Real, class... Terms>
ParticleRates<Dim> particle_rates(const TermList<Dim, Real, Terms...>&,
                                  const typename TermList<Dim, Real, Terms...>::Sums& q, const ParticleState<Dim>& p) {
  using detail::part_of;
  ParticleRates<Dim> out;
  out.drho = (None{} + ... + part_of<Part::drho, Terms>(get<TermSums<Terms>>(q.terms)));
  out.f = (None{} + ... + part_of<Part::force, Terms>(get<TermSums<Terms>>(q.terms)));
  out.f_wall = (None{} + ... + part_of<Part::force_wall, Terms>(get<TermSums<Terms>>(q.terms)));
  // Powers (per V_i): d(E_K)/dt = m u . du/dt = V_i u . f, d(E_C)/dt = V_i (p/rho) drho/dt.
  detail::powers<Dim, Terms...>(q, p, out.w, std::make_index_sequence<n_powers>{});
  for (auto& x : out.w) x *= p.V;
  (detail::add_particle_powers<Terms>(p, out.w), ...);
  return out;
}

} // namespace sloshsph::terms

#pragma once
// Shared helpers of the unit tests: the dimension list for typed tests, a Config whose dr() is a
// chosen spacing, lattice patches (regular or randomly perturbed with a fixed seed), Particles
// filled from positions, and one call of the scheme.
#include "boundary/walls.hpp"
#include "core/config.hpp"
#include "core/types.hpp"
#include "particles/particles.hpp"
#include "scheme/delta_les_sph.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <type_traits>
#include <vector>

namespace sloshsph::test {

// Typed tests over the dimension: TypeParam::value is 2 or 3.
using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;

// A config with dim = Dim, water (rho0 = 1000, nu = 1e-6), and dr() = H / N. The pair
// arithmetic is double (scheme.pair_precision): these tests check operators and conservation to
// double round-off; test_pair_precision.cpp measures what single precision changes.
template <int Dim> Config make_config(int N = 20, double H = 0.02) {
  Config cfg;
  cfg.scheme.pair_precision = PairPrecision::Double;
  cfg.dim = Dim;
  cfg.N = N;
  cfg.fill.height = H;
  cfg.fluid.preset = "water";
  cfg.fluid.rho0 = 1000.0;
  cfg.fluid.nu = 1e-6;
  return cfg;
}

// Points origin + (k_a + 1/2) dr, k_a in [0, n[a]) on every axis a (the last axis varies fastest).
template <int Dim>
std::vector<Vec<Dim>> lattice(const std::array<int, Dim>& n, double dr, const Vec<Dim>& origin = Vec<Dim>::Zero()) {
  std::vector<Vec<Dim>> pts;
  std::array<int, Dim> k{};
  std::size_t total = 1;
  for (int a = 0; a < Dim; ++a) total *= static_cast<std::size_t>(n[a]);
  pts.reserve(total);
  for (std::size_t c = 0; c < total; ++c) {
    std::size_t rem = c;
    for (int a = Dim - 1; a >= 0; --a) {
      k[a] = static_cast<int>(rem % static_cast<std::size_t>(n[a]));
      rem /= static_cast<std::size_t>(n[a]);
    }
    Vec<Dim> x;
    for (int a = 0; a < Dim; ++a) x[a] = origin[a] + (k[a] + 0.5) * dr;
    pts.push_back(x);
  }
  return pts;
}

// A cube of n^Dim lattice points.
template <int Dim> std::vector<Vec<Dim>> cube_lattice(int n, double dr, const Vec<Dim>& origin = Vec<Dim>::Zero()) {
  std::array<int, Dim> counts;
  counts.fill(n);
  return lattice<Dim>(counts, dr, origin);
}

// Moves every coordinate by a uniform random amount in [-amplitude, amplitude].
template <int Dim> void perturb(std::vector<Vec<Dim>>& pts, double amplitude, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-amplitude, amplitude);
  for (auto& x : pts)
    for (int a = 0; a < Dim; ++a) x[a] += dist(gen);
}

// Particles at the given positions, all owned, at rest, density rho, mass rho dr^Dim.
template <int Dim> Particles<Dim> make_particles(const std::vector<Vec<Dim>>& pts, double rho, double dr) {
  Particles<Dim> P;
  P.resize(pts.size());
  P.n_owned = pts.size();
  const double vol = std::pow(dr, Dim);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    P.id[i] = static_cast<Id>(i);
    P.r[i] = pts[i];
    P.u[i].setZero();
    P.rho[i] = rho;
    P.m[i] = rho * vol;
    P.p[i] = 0.0;
    P.V[i] = vol;
    P.grad_rho[i].setZero();
    P.normD[i] = 0.0;
    P.lambda[i] = 0.0;
    P.normal[i].setZero();
    P.free_surface[i] = 0;
    P.du[i].setZero();
    P.source[i] = i;
    P.flip[i] = 0;
  }
  return P;
}

// True when x lies at least `margin` inside the box [lo, hi] on every axis.
template <int Dim> bool inside(const Vec<Dim>& x, const Vec<Dim>& lo, const Vec<Dim>& hi, double margin) {
  for (int a = 0; a < Dim; ++a)
    if (x[a] - lo[a] < margin || hi[a] - x[a] < margin) return false;
  return true;
}

// Indices of the owned particles at least `margin` inside the box [lo, hi] (pass l plus some
// slack to select the particles whose whole kernel support lies inside a patch).
template <int Dim>
std::vector<std::size_t> interior(const Particles<Dim>& P, const Vec<Dim>& lo, const Vec<Dim>& hi, double margin) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < P.n_owned; ++i)
    if (inside<Dim>(P.r[i], lo, hi, margin)) idx.push_back(i);
  return idx;
}

// One evaluation of the scheme.
template <int Dim> struct Evaluation {
  Rates<Dim> rates;
  StageReport report;
};

// a_tank: the tank's vertical acceleration (the heave); A: any (a lateral translation).
template <int Dim>
Evaluation<Dim> evaluate(DeltaLesSph<Dim>& scheme, Particles<Dim>& P, const WallModel<Dim>& walls, const Vec<Dim>& A) {
  Evaluation<Dim> e;
  BodyForce<Dim> f(scheme.g_eff(A), A);
  f.all_axes = true; // the loads along every axis
  scheme.evaluate(P, walls, f, e.rates, e.report);
  return e;
}
template <int Dim> Evaluation<Dim> evaluate(DeltaLesSph<Dim>& scheme, Particles<Dim>& P, const WallModel<Dim>& walls,
                                            double a_tank = 0.0) {
  Evaluation<Dim> e;
  const Vec<Dim> A = frame_acceleration<Dim>(TankState{0, 0, a_tank});
  scheme.evaluate(P, walls, BodyForce<Dim>(scheme.g_eff(A), A), e.rates, e.report);
  return e;
}

// The renormalisation matrix L_i = sum_j r_ji (x) grad_i W_ij V_j recomputed from the scheme's
// neighbour list and kernel (eq. 7), skipping coincident pairs as the scheme does.
template <int Dim>
Mat<Dim> renormalisation_matrix(const DeltaLesSph<Dim>& scheme, const Particles<Dim>& P, std::size_t i) {
  const auto& nl = scheme.neighbours();
  const auto& W = scheme.kernel();
  Mat<Dim> L = Mat<Dim>::Zero();
  for (const std::size_t j : nl.neighbours(i)) {
    const Vec<Dim> r_ji = P.r[j] - P.r[i];
    const double r = r_ji.norm();
    if (r == 0.0) continue;
    L += r_ji * W.grad(r_ji, r).transpose() * P.V[j];
  }
  return L;
}

template <int Dim> double smallest_eigenvalue(const Mat<Dim>& L) {
  Eigen::SelfAdjointEigenSolver<Mat<Dim>> es(L, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

} // namespace sloshsph::test

#pragma once
// The liquid at t = 0 (docs/scheme.md, section 7.3): particles on a Cartesian lattice fitted to the
// tank's bounding box (TankGeometry, boundary/geometry.hpp), kept where the tank is (inside; in
// a tank that is not a box, only the points at least half a spacing from every wall)
// (fill_lattice: spacing dr vertically, L / round(L / dr) along the other axes, so that every
// wall is half a spacing from the first layer and no gap is left where L / dr is not whole),
// filling the layer below the free surface (flat at H, with the static meniscus at every lateral
// wall) or a block. Hydrostatic pressure from the local surface height with the effective gravity
// at t = 0, plus the initial flow's own pressure, density from (3), mass = rho times the lattice
// cell's volume.
#include "boundary/geometry.hpp"
#include "core/config.hpp"
#include "particles/packing.hpp"
#include "particles/particles.hpp"

#include <cstdint>

namespace sloshsph {

// tank_box (the box of [tank] in the solver's axes) lives in boundary/geometry.hpp.

// Height of the initial free surface above the tank bottom at lateral position x (m); the
// meniscus rises at the faces of the tank's bounding box.
template <int Dim> double initial_surface(const Config& cfg, const TankGeometry<Dim>& geometry, const Vec<Dim>& x);

// The velocity (m/s) and the extra pressure (Pa, added to the hydrostatic one) of cfg.initial at
// position x (docs/case_file.md, [initial]):
//   taylor_green:  u = U (sin kx cos kz, -cos kx sin kz), p = rho0 U^2 / 4 (cos 2kx + cos 2kz),
//                  k = 2 pi / L (an exact steady solution of Euler, decaying as exp(-2 nu k^2 t));
//   shear:         u = U sin(k z) e_x, k = 2 pi / D (decays as exp(-nu k^2 t), E_K as twice that);
//   standing_wave: u = grad phi, phi = a omega cos(kx) cosh(kz) / (k sinh kH), k = pi / L,
//                  omega^2 = g k tanh(kH): the first linear sloshing mode as its elevation
//                  a sin(omega t) cos(kx) passes through zero.
template <int Dim> struct InitialFlowValue {
  Vec<Dim> u;
  double p;
};
template <int Dim> InitialFlowValue<Dim> initial_flow(const Config& cfg, const Vec<Dim>& x);

// The fill lattice: particles per axis over the tank's whole bounding box (1 on the unused third
// axis in 2D), their spacing (m) and the volume of one lattice cell (m^n); particle k of axis a
// sits at coord(k, a) = origin[a] + (k + 1/2) spacing[a], origin the bounding box's low corner.
template <int Dim> struct Lattice {
  std::int64_t count[3] = {1, 1, 1}; // 64-bit: a huge resolution.N must not wrap (issue 56)
  Vec<Dim> origin;
  Vec<Dim> spacing;
  double cell_volume;
  double coord(std::int64_t k, int a) const { return origin[a] + (k + 0.5) * spacing[a]; }
};
template <int Dim> Lattice<Dim> fill_lattice(const Config& cfg, const TankGeometry<Dim>& geometry);
// In a tank that is not a box the walls cut the lattice anywhere: the fill keeps only the points
// at least this far from every wall (half the smallest spacing, less a rounding margin), and the
// dummy walls (DummyWalls) take the points of the band it leaves, so that the liquid and the
// walls together hold the whole lattice, as in the box (m).
template <int Dim> double fill_clearance(const Lattice<Dim>& lat) { return 0.5 * lat.spacing.minCoeff() * (1 - 1e-9); }
// The same in the case's own tank (make_tank_geometry).
template <int Dim> Lattice<Dim> fill_lattice(const Config& cfg);
// True where the fill puts a particle at the lattice point x, `surface` its initial_surface:
// inside the walls (in a tank that is not a box, at least fill_clearance from them), inside the
// block of [fill] if there is one, and below the surface. initial_state builds and count_fill
// (run/fill_count.hpp) counts the particles of the same test.
template <int Dim> bool fill_holds(const Config& cfg, const TankGeometry<Dim>& geometry, const Lattice<Dim>& lat,
                                   const Vec<Dim>& x, double surface);

// Fills P with the owned fluid particles inside the tank (ids 0..n-1 in lattice order); a_tank0
// is the tank acceleration at t = 0 (m/s^2).
// With `ranks` > 1 (a run split over MPI ranks), only every ranks-th particle of the lattice,
// from `rank` on, is kept (the ids stay those of the whole lattice): each rank holds its share,
// which the run's first rebalance sends where the split puts it. Throws when the whole lattice
// holds no particle. Where packing_iterations(cfg) > 0 the sites are packed against the walls
// first (particles/packing.hpp), every rank packing the whole fill; `packing`, when given, gets
// its report.
template <int Dim> Particles<Dim> initial_state(const Config& cfg, const TankGeometry<Dim>& geometry, double a_tank0,
                                                int rank = 0, int ranks = 1, PackingReport* packing = nullptr);
// The same in the case's own tank (make_tank_geometry).
template <int Dim> Particles<Dim> initial_state(const Config& cfg, double a_tank0);

} // namespace sloshsph

#pragma once
// Dummy wall particles (walls.model = "dummy"; issue 55): layers of particles fixed in the tank
// frame that fill the solid outside the tank to the depth of the kernel support l, with the state
// of Adami, Hu & Adams, "A generalized wall boundary condition for smoothed particle
// hydrodynamics", J. Comput. Phys. 231 (2012) 7057-7075 (below: "Adami"). Unlike the mirror ghosts
// they need no plane walls, only the tank's signed distance (TankGeometry), so the same model
// serves curved tanks, STL meshes and baffles. The wall range holds the dummy particles within
// `reach` of an owned fluid particle; each is filled from its fluid neighbours, found by a search
// of its own (wall -> fluid) at make_ghosts and reused while the scheme reuses its neighbour list.
//
// Baffles thinner than l: each face's layers continue past the plate's far face to the depth l
// (particles of their own, labelled with the face's side), and the plates hide the pairs across
// them from every pass (plate_view), so the liquid on one side sees a full wall and nothing of the
// other side but through the opening.
//
// Determinism: each dummy particle writes only itself, and its sums run over its fluid neighbours
// in ascending index (= Particles::order on one process), whatever the thread count.
#include "boundary/baffled_tank.hpp"
#include "boundary/geometry.hpp"
#include "boundary/walls.hpp"
#include "core/config.hpp"
#include "core/types.hpp"
#include "kernel/wendland.hpp"
#include "particles/particles.hpp"

#include <cstdint>
#include <vector>

namespace sloshsph {

template <int Dim> class DummyWalls final : public WallModel<Dim> {
 public:
  // The dummy particles of `geometry` at the fluid lattice spacing of `cfg` (fill_lattice),
  // continued outward from the tank's bounding box: every lattice point outside the walls and less
  // than l from them, and in a tank that is not a box the points inside that the fill leaves out
  // (closer than fill_clearance to a wall). Periodic axes are refused.
  DummyWalls(const Config& cfg, const TankGeometry<Dim>& geometry);

  void make_ghosts(Particles<Dim>& P, double reach) const override;
  std::size_t count_images(const Particles<Dim>& P, double reach) const override;
  void move_ghosts(Particles<Dim>&) const override {} // fixed in the tank frame
  void update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const override;
  void update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const override;
  void update_surface(Particles<Dim>& P) const override;
  void update_shifting(Particles<Dim>& P) const override;
  bool no_slip() const override { return no_slip_; }
  const PlateView<Dim>* plate_view() const override { return plates_.n ? &view_ : nullptr; }

  // Every dummy particle, in the order of the wall range (its `source` indexes this).
  const std::vector<Vec<Dim>>& positions() const { return x_; }
  // The volume of one dummy particle (m^3, m^2 in 2D): the fluid lattice's cell.
  double cell_volume() const { return cell_volume_; }

 private:
  // For each dummy particle, the fluid particles [0, wall_begin()) closer than `reach`, ascending.
  std::vector<std::vector<std::uint32_t>> search(const Particles<Dim>& P, double reach) const;

  // Whether the pair (dummy particle g, fluid particle f) interacts: no plate hides it.
  bool sees(const Particles<Dim>& P, std::size_t g, std::size_t f) const {
    return !plates_.n || view_.visible(P.r[g].data(), g, P.r[f].data(), f);
  }

  std::vector<Vec<Dim>> x_;
  // The baffles' plates (a BaffledTank), opaque to the kernel (neighbours/plate_view.hpp): their
  // faces and extended openings, each dummy particle's label (0, or +-(plate + 1): a layer of that
  // plate's high or low face past its far face), the labels of the wall range of the last
  // make_ghosts, and the view over them that the scheme reads.
  PlateArrays<Dim> plates_;
  std::vector<std::int8_t> label_;
  mutable std::vector<std::int8_t> wall_label_;
  mutable PlateView<Dim> view_;
  WendlandC2<Dim> kernel_;
  double l2_, rho0_, c0_, p_min_, cell_volume_;
  bool no_slip_, suction_, no_slip_continuity_;
  // The fluid neighbour candidates of each particle of the wall range at the last make_ghosts
  // (within l + skin then; the scheme rebuilds before anyone moved half a skin).
  mutable std::vector<std::vector<std::uint32_t>> near_;
};

} // namespace sloshsph

#pragma once
// Packing of the initial fill against walls that cut the lattice (docs/scheme.md, section 7.4;
// issue 55). A curved wall cuts the fill lattice anywhere, so the first layer of liquid stands
// between 0 and 1 spacing from it, where a box's stands at half a spacing; with moving images
// (ImageWalls) a particle close to the wall then meets its own image, the kernel behind the wall
// is over- or under-full, and the liquid is released from a state that is not at rest (the disc
// of cases/test/cylinder_2d.toml: bottom pressure 2.6% off). The packing moves the particles,
// before t = 0, down the gradient of the kernel's fullness
//   dx_i = -(l^2 / 8) sum_j grad_i W_ij V_j      (the particle shifting of Lind et al. 2012)
// over the liquid and the wall model's images, the gradient's slope held at its steepest inside
// l / 4 (the Wendland slope vanishes as two particles meet: a particle pushed towards the wall
// would stop feeling its own image). The flat initial free surface is closed by a mirror of its
// own (of the liquid and of the wall's images below it), so the liquid's domain, inside the walls
// and below H, is closed for the packing and the top layer stays at its lattice height. Each step
// is capped at a twentieth of dr; a step that would leave the liquid's domain is not taken. The
// case's fill.packing sets the iterations (by default 200 with moving images in a tank that is
// not a box, else none). Deterministic: each particle's step is computed from the positions of
// the previous iteration alone, its sum in neighbour-row order.
#include "boundary/geometry.hpp"
#include "core/config.hpp"
#include "core/types.hpp"

#include <vector>

namespace sloshsph {

struct PackingReport {
  int iterations = 0;      // iterations made
  double first_step = 0.0; // the largest displacement of the first iteration (in dr)
  double last_step = 0.0;  // the largest displacement of the last iteration (in dr)
  double moved = 0.0;      // the largest distance a particle moved from its lattice point (in dr)
};

// Packs the positions r (the whole fill, every particle of the lattice, in its order) of a layer
// up to height `surface`, each of volume `cell_volume`, in the tank of cfg for `iterations`.
template <int Dim> PackingReport pack_fill(const Config& cfg, const TankGeometry<Dim>& geometry, double surface,
                                           double cell_volume, int iterations, std::vector<Vec<Dim>>& r);

} // namespace sloshsph

#pragma once
// The particles of t = 0 counted from the lattice formula, without building them (sloshsph info
// and the memory pre-flight, issue 56: building them took minutes and gigabytes at N = 3000).
// The count follows initial_state (particles/initial_state.cpp) and MirrorWalls::make_ghosts
// (boundary/walls.hpp) test for test: a lateral lattice axis is cut into runs of columns alike
// (same meniscus rise, same walls within reach), the columns' heights come from the vertical
// axis by bisection, so the cost grows with the width of the wall bands only. Where a band holds
// more than `max_explicit` columns (a huge N with a meniscus) every few columns stand for their
// neighbours and the count is approximate. That is for a box tank with mirror ghosts
// (TankGeometry::is_box, boundary/geometry.hpp). Another shape, or dummy walls, is counted point by
// point over the lattice (the fill's test, fill_holds, and DummyWalls' positions or the faces the
// moving images reflect across, TankGeometry::faces_near), exactly, up to
// max_points lattice points; beyond, another shape gets its bounding box's count, the liquid
// scaled by the ratio of the volumes below the fill (approximate: `exact` false). A packed fill
// (fill.packing) has its images counted at the lattice sites before the packing (approximate).
#include "boundary/geometry.hpp"
#include "core/config.hpp"

namespace sloshsph {

struct FillCount {
  double fluid = 0;            // owned fluid particles (double: no wrap-around at any size)
  double ghosts = 0;           // wall ghosts of make_ghosts at `reach`
  bool exact = true;           // false where wall bands were sampled or a shape was scaled
  const char* about = nullptr; // why not exact
};
// The lattice points up to which a tank that is not a box, or one with dummy walls, is counted
// point by point (a bit each).
inline constexpr double max_points = double(1L << 27);

template <int Dim>
FillCount count_fill(const Config& cfg, const TankGeometry<Dim>& geometry, double reach, long max_explicit = 1L << 15);
// The same in the case's own tank (make_tank_geometry).
template <int Dim> FillCount count_fill(const Config& cfg, double reach, long max_explicit = 1L << 15);

} // namespace sloshsph

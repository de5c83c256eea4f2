#pragma once
// Opaque plates (issue 55): which pairs a baffle lets interact. A plate thinner than twice the
// kernel support would otherwise let the liquid on its two sides act on each other through it
// (pressure, viscosity, density diffusion, the free-surface tests). Plate p spans x0[p] <= x <=
// x1[p]; a particle is before it (x < x0), in it (the plate's own wall particles, the liquid in its
// opening) or beyond it (x > x1). A particle before it and one beyond it interact only through the
// opening: when the segment between them crosses the mid-plane strictly inside it (an opening that
// reaches the box's floor, lid or side walls is open beyond them, where those walls' particles
// continue). A particle in the plate is seen from both sides.
//
// Each side of a plate has wall particles of its own (wall_label: +-(p + 1), the plate's high or
// low side), filled from its own liquid: the plate's (the same places twice) and, for a plate
// thinner than l, its face's layers past the far face. A particle sees them from that side of the
// mid-plane only, and a layer past the far face only where the line of sight crosses the
// mid-plane outside the opening (meets the plate): through the opening the other side's own
// particles are there.
//
// Decided on the current positions at every evaluation (SupportRow), so the results do not depend
// on the neighbour list's skin or on when it was built; symmetric in i and j to the bit (the
// crossing is computed from the particle with the smaller x), so pair forces stay antisymmetric.
// Plain arrays: the pair kernels, compiled per instruction set, inline it.
#include <cstddef>
#include <cstdint>

namespace sloshsph {

template <int Dim> struct PlateView {
  int n = 0;                               // plates
  const double* x0 = nullptr;              // m, each plate's low face
  const double* x1 = nullptr;              // m, each plate's high face
  const double* lo = nullptr;              // m, Dim per plate: the opening's lateral bounds (a >= 1),
  const double* hi = nullptr;              // -inf / inf where it reaches the box; lo = hi: closed
  std::size_t wall_begin = 0;              // particles from here on are wall particles
  const std::int8_t* wall_label = nullptr; // per wall particle: 0, or +-(p + 1): a layer of plate p's high or low side

  // Whether particles i and j (positions xi, xj, Dim each) interact.
  [[gnu::always_inline]] bool visible(const double* xi, std::size_t i, const double* xj, std::size_t j) const {
    const int vi = i < wall_begin ? 0 : wall_label[i - wall_begin];
    const int vj = j < wall_begin ? 0 : wall_label[j - wall_begin];
    for (int p = 0; p < n; ++p) {
      const int li = vi == p + 1 ? 1 : vi == -(p + 1) ? -1 : 0;
      const int lj = vj == p + 1 ? 1 : vj == -(p + 1) ? -1 : 0;
      if (li || lj) {
        // One side's wall particle k, seen from the other particle o. (Wall particles are never
        // each other's neighbours.)
        const double m = 0.5 * (x0[p] + x1[p]);
        const int side = li ? li : lj;
        const double* k = li ? xi : xj;
        const double* o = li ? xj : xi;
        if ((o[0] >= m ? 1 : -1) != side) return false;
        const bool past_far_face = side < 0 ? k[0] > x1[p] : k[0] < x0[p];
        if (past_far_face && through_opening(xi, xj, p)) return false;
      } else {
        const bool before_i = xi[0]<x0[p], beyond_i = xi[0]> x1[p];
        const bool before_j = xj[0]<x0[p], beyond_j = xj[0]> x1[p];
        if (((before_i && beyond_j) || (beyond_i && before_j)) && !through_opening(xi, xj, p)) return false;
      }
    }
    return true;
  }

  // The segment between xi and xj (on different sides of plate p's mid-plane) crosses it strictly
  // inside the opening; computed from the point with the smaller x, so that (i, j) and (j, i)
  // round alike.
  [[gnu::always_inline]] bool through_opening(const double* xi, const double* xj, int p) const {
    const bool swap = xj[0] < xi[0];
    const double* a = swap ? xj : xi;
    const double* b = swap ? xi : xj;
    const double m = 0.5 * (x0[p] + x1[p]);
    if (!(a[0] < m && b[0] >= m)) return false; // no crossing: not through the opening
    const double t = (m - a[0]) / (b[0] - a[0]);
    for (int d = 1; d < Dim; ++d) {
      const double c = a[d] + t * (b[d] - a[d]);
      if (!(c > lo[p * Dim + d] && c < hi[p * Dim + d])) return false;
    }
    return true;
  }
};

} // namespace sloshsph

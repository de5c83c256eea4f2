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
  double reach = 0;                        // m, twice the kernel support l

  [[gnu::always_inline]] double mid(int p) const { return 0.5 * (x0[p] + x1[p]); }

  // Whether any plate can hide a pair of a particle at x within the support: only where x lies
  // less than 2 l from a plate (a side's labelled particles lie within l of it), so that the rows
  // far from every plate skip the test.
  [[gnu::always_inline]] bool near(const double* x) const {
    for (int p = 0; p < n; ++p)
      if (x[0] > x1[p] - reach && x[0] < x0[p] + reach) return true;
    return false;
  }

  // Whether particles i and j (positions xi, xj, Dim each) interact. Most pairs are decided by a
  // few comparisons: a plate matters to an unlabelled pair only when one lies before it and the
  // other beyond it.
  [[gnu::always_inline]] bool visible(const double* xi, std::size_t i, const double* xj, std::size_t j) const {
    const int vi = i < wall_begin ? 0 : wall_label[i - wall_begin];
    const int vj = j < wall_begin ? 0 : wall_label[j - wall_begin];
    const int labelled = (vi ? (vi < 0 ? -vi : vi) : vj < 0 ? -vj : vj) - 1; // its plate, or -1
    for (int p = 0; p < n; ++p) {
      if (p == labelled) {
        // One side's wall particle k, seen from the other particle o (wall particles are never
        // each other's neighbours): from that side of the mid-plane only, and a layer past the
        // far face only where the line of sight meets the plate.
        const int side = (vi ? vi : vj) > 0 ? 1 : -1;
        const double* k = vi ? xi : xj;
        const double* o = vi ? xj : xi;
        const double m = mid(p);
        if ((o[0] >= m ? 1 : -1) != side) return false;
        const bool past_far_face = side < 0 ? k[0] > x1[p] : k[0] < x0[p];
        if (past_far_face && through_opening(xi, xj, p)) return false;
      } else if (((xi[0] < x0[p] && xj[0] > x1[p]) || (xj[0] < x0[p] && xi[0] > x1[p])) &&
                 !through_opening(xi, xj, p)) {
        return false;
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
    const double m = mid(p);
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

#pragma once
// The one walk over a row of the neighbour list that the scheme takes: the row's neighbours in
// row order, each with x_ji and |x_ji|^2 differenced and summed in double on the particles' own
// positions, and whether it lies within the support (r2_min <= |x_ji|^2 < l2). The pair kernels
// fill their blocks from it (every neighbour, branch-free: step) and the surface pass visits the
// pairs within the support (next). Deciding the pairs by this one test, and in row order, is what
// keeps the results independent of the list's skin and of when it was built (restarts bitwise).
// Where the tank has plates thinner than the support, a pair the plate hides (plate_view.hpp) is
// outside the support too: the one test decides it for every pass.
// Plain arrays: the kernels, compiled per instruction set, inline it.
#include "neighbours/plate_view.hpp"
#include "neighbours/row_codec.hpp"

#include <cstddef>

namespace sloshsph {

template <int Dim> class SupportRow {
 public:
  // Row i of the list, with positions pos (Dim per particle) and the tank's plates (none: null).
  [[gnu::always_inline]] SupportRow(NeighbourRow row, const double* pos, std::size_t i, double r2_min, double l2,
                                    const PlateView<Dim>* plates = nullptr)
      : row_(row), pos_(pos), plates_(plates), i_(i), r2_min_(r2_min), l2_(l2) {
    for (int a = 0; a < Dim; ++a) x_i_[a] = pos[i * Dim + a];
    if (plates_ && !plates_->near(x_i_)) plates_ = nullptr; // no plate within reach: none hides a pair
  }

  // The row's next neighbour j, within the support or not (within says), with x_ji and |x_ji|^2.
  [[gnu::always_inline]] bool step(unsigned& j, double (&r_ji)[Dim], double& r2, bool& within) {
    if (!row_.next(j)) return false;
    within = distance(j, r_ji, r2);
    return true;
  }
  // The row's next neighbour within the support.
  [[gnu::always_inline]] bool next(unsigned& j, double (&r_ji)[Dim], double& r2) {
    for (bool within; step(j, r_ji, r2, within);)
      if (within) return true;
    return false;
  }
  // The same among the neighbours j for which keep(j) holds, tested first (cheaper than a distance).
  template <class Keep> [[gnu::always_inline]] bool next_if(Keep&& keep, unsigned& j, double (&r_ji)[Dim], double& r2) {
    while (row_.next(j))
      if (keep(j) && distance(j, r_ji, r2)) return true;
    return false;
  }

 private:
  // x_ji and |x_ji|^2, summed axis by axis from the first (no 0 + first: the same bits, one add
  // less); whether j lies within the support and no plate hides it.
  [[gnu::always_inline]] bool distance(unsigned j, double (&r_ji)[Dim], double& r2) const {
    for (int a = 0; a < Dim; ++a) r_ji[a] = pos_[std::size_t{j} * Dim + a] - x_i_[a];
    r2 = r_ji[0] * r_ji[0];
    for (int a = 1; a < Dim; ++a) r2 += r_ji[a] * r_ji[a];
    return r2 >= r2_min_ && r2 < l2_ && (!plates_ || plates_->visible(x_i_, i_, pos_ + std::size_t{j} * Dim, j));
  }

  NeighbourRow row_;
  const double* pos_;
  const PlateView<Dim>* plates_;
  std::size_t i_;
  double x_i_[Dim];
  double r2_min_, l2_;
};

} // namespace sloshsph

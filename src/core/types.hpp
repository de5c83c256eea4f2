#pragma once
// Basic types shared by every layer. Dim is 2 (x-z plane) or 3 (x-y-z); z is always the last axis
// and points up, against gravity.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace sloshsph {

template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;

using Id = std::int64_t;

// Index of the vertical axis.
template <int Dim> constexpr int z_axis = Dim - 1;

// The unit vertical vector e_z.
template <int Dim> inline Vec<Dim> e_z() {
  Vec<Dim> e = Vec<Dim>::Zero();
  e[z_axis<Dim>] = 1.0;
  return e;
}

// Resizes v to n. When v must grow, it reserves n + n/16 rather than letting the vector double:
// the ghost and neighbour arrays change size a little at every stage, and should neither
// reallocate at every stage nor hold up to twice the room they use.
template <class Vector> void resize_with_headroom(Vector& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 16);
  v.resize(n);
}

} // namespace sloshsph

#include "boundary/cylinder_tank.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sloshsph {

template <int Dim> CylinderTank<Dim>::CylinderTank(double radius, double width) : R_(radius), W_(width) {
  if (!(R_ > 0) || (Dim == 3 && !(W_ > 0))) throw std::invalid_argument("cylinder tank: radius and width must be > 0");
}

template <int Dim> Vec<2> CylinderTank<Dim>::radial(const Vec<Dim>& x) const {
  return Vec<2>(x[0] - R_, x[z_axis<Dim>] - R_);
}

template <int Dim> double CylinderTank<Dim>::end_excess(const Vec<Dim>& x) const {
  if constexpr (Dim == 3) return std::abs(x[1] - 0.5 * W_) - 0.5 * W_;
  return -std::numeric_limits<double>::infinity();
}

template <int Dim> bool CylinderTank<Dim>::inside(const Vec<Dim>& x) const {
  return radial(x).squaredNorm() < R_ * R_ && end_excess(x) < 0;
}

// The capped cylinder's exact distance: with d = (rho - R, |y - W/2| - W/2), |max(d, 0)| outside
// and max(d_1, d_2) inside (2D: rho - R).
template <int Dim> double CylinderTank<Dim>::signed_distance(const Vec<Dim>& x) const {
  const double dr = radial(x).norm() - R_;
  if constexpr (Dim == 2) {
    return dr;
  } else {
    const double dy = end_excess(x);
    if (dr <= 0 && dy <= 0) return std::max(dr, dy);
    return std::hypot(std::max(dr, 0.0), std::max(dy, 0.0));
  }
}

template <int Dim> Vec<Dim> CylinderTank<Dim>::normal(const Vec<Dim>& x) const {
  const Vec<2> q = radial(x);
  const double rho = q.norm();
  Vec<Dim> e_r = Vec<Dim>::Zero(); // the radial direction (at the axis: down, to the bottom)
  if (rho > 0) {
    e_r[0] = q[0] / rho;
    e_r[z_axis<Dim>] = q[1] / rho;
  } else {
    e_r[z_axis<Dim>] = -1;
  }
  if constexpr (Dim == 2) {
    return e_r;
  } else {
    const double dr = rho - R_, dy = end_excess(x);
    Vec<3> e_y = Vec<3>::Zero();
    e_y[1] = x[1] > 0.5 * W_ ? 1.0 : -1.0;
    if (dr > 0 || dy > 0) return (std::max(dr, 0.0) * e_r + std::max(dy, 0.0) * e_y).normalized();
    return dr >= dy ? e_r : e_y; // inside: the nearer wall (the curved one on a tie)
  }
}

template <int Dim> bool CylinderTank<Dim>::faces_near(const Vec<Dim>& x, double reach, NearFaces<Dim>& out) const {
  out.count = 0;
  const double rho = radial(x).norm();
  if (rho > 0 && R_ - rho < reach) out.face[out.count++] = face(0, x); // on the axis: no nearest point
  if constexpr (Dim == 3) {
    add_nearer_wall(x, 1, 0.0, 1, W_, 2, reach, out, [this](int id, const Vec<Dim>& y) { return face(id, y); });
  }
  return true;
}

template <int Dim> WallFace<Dim> CylinderTank<Dim>::face(int id, const Vec<Dim>& x) const {
  WallFace<Dim> f{id, x, Vec<Dim>::Zero(), id != 0};
  if (id == 0) {
    const Vec<2> q = radial(x);
    const double rho = q.norm();
    const Vec<2> e = rho > 0 ? Vec<2>(q / rho) : Vec<2>(0.0, -1.0);
    f.normal[0] = e[0];
    f.normal[z_axis<Dim>] = e[1];
    f.point[0] = R_ + R_ * e[0];
    f.point[z_axis<Dim>] = R_ + R_ * e[1];
  } else if constexpr (Dim == 3) {
    f.point[1] = id == 2 ? W_ : 0.0;
    f.normal[1] = id == 2 ? 1.0 : -1.0;
  }
  return f;
}

template <int Dim> double CylinderTank<Dim>::volume() const { return volume_below(2 * R_, 1.0); }

template <int Dim> double CylinderTank<Dim>::volume_below(double z, double factor) const {
  const double h = std::clamp(z, 0.0, 2 * R_), c = R_ - h; // c: the chord's height below the centre
  const double segment =
      R_ * R_ * std::acos(std::clamp(c / R_, -1.0, 1.0)) - c * std::sqrt(std::max(h * (2 * R_ - h), 0.0));
  double v = factor;
  if constexpr (Dim == 3) v = v * W_;
  return v * segment;
}

template <int Dim> BoundingBox<Dim> CylinderTank<Dim>::bounding_box() const {
  Vec<Dim> hi = Vec<Dim>::Constant(2 * R_);
  if constexpr (Dim == 3) hi[1] = W_;
  return {Vec<Dim>::Zero(), hi};
}

template class CylinderTank<2>;
template class CylinderTank<3>;

} // namespace sloshsph

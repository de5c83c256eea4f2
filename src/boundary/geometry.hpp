#pragma once
// The tank's shape behind one interface (issue 54, "the boundary as a seam"): what the run, the
// initial fill, the cost estimate and the energy budget ask of the walls' shape. The shapes of
// the case file are the rectangular box [0, L] x [0, W] x [0, D] (BoxTank), with its periodic
// axes, the horizontal cylinder inscribed in it (CylinderTank) and the box with baffles
// (BaffledTank); MeshTank (STL surfaces) is another implementation of the same calls.
// make_tank_geometry (below) is the one place that builds a case's geometry.
//
// Who asks what: Simulation::keep_inside (put_back), Simulation::sort_by_cell (bounding_box),
// initial_state and fill_lattice (inside, signed_distance, bounding_box, periodic), count_fill and estimate_run
// (bounding_box, is_box), EnergyBudget's dE (volume_below), make_wall_model (is_box,
// bounding_box, periodic: mirror ghosts need a box).
#include "core/config.hpp"
#include "core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace sloshsph {

// The tank box in the solver's axes: (L, D) in 2D, (L, W, D) in 3D.
template <int Dim> Vec<Dim> tank_box(const Config& cfg) {
  Vec<Dim> b;
  b[0] = cfg.tank.length;
  if constexpr (Dim == 3) b[1] = cfg.tank.width;
  b[z_axis<Dim>] = cfg.tank.height;
  return b;
}

// An axis-aligned box [lo, hi] (m).
template <int Dim> struct BoundingBox { Vec<Dim> lo, hi; };

// One smooth piece of the walls as seen from a point x, for the moving images (image_walls.hpp):
// face `id` of the shape, its point nearest to x, the outward normal there, and whether the face
// is a plane (an image across a plane keeps its source's volume exactly).
template <int Dim> struct WallFace {
  int id = -1;
  Vec<Dim> point = Vec<Dim>::Zero(), normal = Vec<Dim>::Zero();
  bool flat = true;
};
// The faces near a point: at most three (a box's corner; the rim of a capped cylinder).
template <int Dim> struct NearFaces {
  int count = 0;
  std::array<WallFace<Dim>, 3> face{};
};

// The nearer of the walls at lo and hi along axis a (face ids lo_id, hi_id, face(id, x) their
// nearest points) appended to out when closer than reach; the low one on a tie. The per-axis rule
// of the box's faces, which the box with plates and the cylinder's end walls share.
template <int Dim, class FaceOf> void add_nearer_wall(const Vec<Dim>& x, int a, double lo, int lo_id, double hi,
                                                      int hi_id, double reach, NearFaces<Dim>& out,
                                                      const FaceOf& face) {
  const double d_lo = x[a] - lo, d_hi = hi - x[a];
  if (d_lo < reach && d_lo <= d_hi) out.face[out.count++] = face(lo_id, x);
  else if (d_hi < reach) out.face[out.count++] = face(hi_id, x);
}

template <int Dim> class TankGeometry {
 public:
  virtual ~TankGeometry() = default;
  // True where x is strictly inside the walls. A periodic axis has no walls: every coordinate
  // along it is inside (put_back brings it back into the period).
  virtual bool inside(const Vec<Dim>& x) const = 0;
  // The distance from x to the nearest wall (m), negative inside, positive outside; -inf where the
  // tank has no wall at all (every axis periodic).
  virtual double signed_distance(const Vec<Dim>& x) const = 0;
  // The outward unit normal of the wall nearest to x (the gradient of signed_distance); zero
  // where the tank has no wall.
  virtual Vec<Dim> normal(const Vec<Dim>& x) const = 0;
  // The tank's volume (m^3; m^2, per m of width, in 2D).
  virtual double volume() const = 0;
  // factor times the tank's volume below height z above the bottom (m^3, m^2 in 2D), the factor
  // multiplied in first: the energy scale rho0 g L W H of the budget keeps the bits of its
  // product in that order.
  virtual double volume_below(double z, double factor) const = 0;
  // The smallest axis-aligned box holding the tank; along a periodic axis, one period.
  virtual BoundingBox<Dim> bounding_box() const = 0;
  // Bit a set: axis a is periodic (walls.periodic), with no walls across it.
  virtual unsigned periodic() const = 0;
  // True when the tank is its bounding box, walled on the faces of the non-periodic axes: mirror
  // ghosts (MirrorWalls) and the counted fill (count_fill) need that.
  virtual bool is_box() const = 0;
  // The safety net of Simulation::keep_inside for one particle at x with velocity u: along a
  // periodic axis x goes back into the period; a particle closer than `margin` to a wall (or
  // beyond it) is reflected about the surface `margin` inside the wall, but kept at most `depth`
  // from the wall, and loses the velocity component into the wall. True when a wall moved it
  // (the energy that changes is then booked; a periodic wrap books nothing).
  virtual bool put_back(Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) const = 0;
  // The faces closer than reach to x, ascending id (the three nearest if more are), for the
  // moving images; false where the shape has no such faces (the default: baffles, whose plates
  // are thinner than the reach, and periodic axes).
  virtual bool faces_near(const Vec<Dim>& /*x*/, double /*reach*/, NearFaces<Dim>& /*out*/) const { return false; }
  // Face id (one of faces_near's) seen from x: its nearest point and normal.
  virtual WallFace<Dim> face(int /*id*/, const Vec<Dim>& /*x*/) const { return {}; }
  // A face made of pieces (a mesh's triangles): those of face id that can hold the nearest point
  // of any point within `slack` of x, in the face's order, so that face(id, y, pieces) for such
  // a y is face(id, y) bit for bit, at the cost of a few pieces; empty for the other shapes.
  virtual void face_pieces(int /*id*/, const Vec<Dim>& /*x*/, double /*slack*/, std::vector<std::uint32_t>& out) const {
    out.clear();
  }
  virtual WallFace<Dim> face(int id, const Vec<Dim>& x, const std::vector<std::uint32_t>& /*pieces*/) const {
    return face(id, x);
  }
};

// put_back for a tank without periodic axes, from its signed distance and normal: a particle
// closer than margin to the nearest wall (or beyond it) is moved along that wall's normal to
// min(2 margin - inward, depth) inside, inward = -signed_distance, and loses its velocity into
// the wall. What MeshTank does; BoxTank does it axis by axis.
template <int Dim>
bool reflect_inside(const TankGeometry<Dim>& tank, Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) {
  const double inward = -tank.signed_distance(x); // negative outside
  if (inward >= margin) return false;
  const Vec<Dim> n = tank.normal(x); // outward
  const double target = std::min(2 * margin - inward, depth);
  x -= (target - inward) * n;
  u -= std::max(u.dot(n), 0.0) * n;
  return true;
}

// The rectangular tank [0, size] with the periodic axes in `periodic` (no walls across them).
template <int Dim> class BoxTank final : public TankGeometry<Dim> {
 public:
  explicit BoxTank(const Vec<Dim>& size, unsigned periodic = 0) : size_(size), periodic_(periodic) {}

  bool inside(const Vec<Dim>& x) const override {
    for (int a = 0; a < Dim; ++a)
      if (walled(a) && !(x[a] > 0.0 && x[a] < size_[a])) return false;
    return true;
  }

  // The box's exact signed distance: with q_a = |x_a - c_a| - size_a / 2 over the walled axes,
  // |max(q, 0)| outside and max_a q_a inside.
  double signed_distance(const Vec<Dim>& x) const override {
    double outside = 0, inner = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < Dim; ++a) {
      if (!walled(a)) continue;
      const double q = excess(x, a);
      inner = std::max(inner, q);
      if (q > 0) outside += q * q;
    }
    return inner > 0 ? std::sqrt(outside) : inner;
  }

  Vec<Dim> normal(const Vec<Dim>& x) const override {
    Vec<Dim> n = Vec<Dim>::Zero();
    int nearest = -1;
    double best = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < Dim; ++a) {
      if (!walled(a)) continue;
      const double q = excess(x, a);
      if (q > 0) n[a] = side(x, a) * q; // outside: towards x from its nearest point on the box
      if (q > best) {                   // the first axis of the largest q (the low wall on a tie)
        best = q;
        nearest = a;
      }
    }
    if (nearest < 0) return n; // no walls
    if (best > 0) return n.normalized();
    n[nearest] = side(x, nearest);
    return n;
  }

  double volume() const override { return volume_below(size_[z_axis<Dim>], 1.0); }

  double volume_below(double z, double factor) const override {
    double v = factor;
    for (int a = 0; a < Dim - 1; ++a) v = v * size_[a];
    return v * std::clamp(z, 0.0, size_[z_axis<Dim>]);
  }

  BoundingBox<Dim> bounding_box() const override { return {Vec<Dim>::Zero(), size_}; }
  unsigned periodic() const override { return periodic_; }
  bool is_box() const override { return true; }

  // Axis by axis, as the box's walls are planes. The floating-point operations and their order are
  // part of the results (a run's bits depend on them): keep them as they are.
  bool put_back(Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) const override {
    bool moved = false;
    for (int a = 0; a < Dim; ++a) {
      const double L = size_[a];
      if (!walled(a)) { // no wall: back into [0, L) by whole periods
        x[a] -= L * std::floor(x[a] / L);
        if (x[a] >= L) x[a] = 0.0; // -tiny + L rounds to L
      } else if (x[a] < margin) {
        x[a] = std::min(2 * margin - x[a], depth);
        u[a] = std::max(u[a], 0.0);
        moved = true;
      } else if (x[a] > L - margin) {
        x[a] = std::max(L - (x[a] - (L - margin)) - margin, L - depth);
        u[a] = std::min(u[a], 0.0);
        moved = true;
      }
    }
    return moved;
  }

  // Face 2 a is the wall x_a = 0, face 2 a + 1 the wall x_a = size_a: along each walled axis the
  // nearer one, as the mirror ghosts take it (the low one on a tie).
  bool faces_near(const Vec<Dim>& x, double reach, NearFaces<Dim>& out) const override {
    if (periodic_) return false;
    out.count = 0;
    for (int a = 0; a < Dim; ++a)
      add_nearer_wall(x, a, 0.0, 2 * a, size_[a], 2 * a + 1, reach, out,
                      [this](int id, const Vec<Dim>& y) { return face(id, y); });
    return true;
  }
  WallFace<Dim> face(int id, const Vec<Dim>& x) const override {
    const int a = id / 2;
    const bool high = id % 2;
    WallFace<Dim> f{id, x, Vec<Dim>::Zero(), true};
    f.point[a] = high ? size_[a] : 0.0;
    f.normal[a] = high ? 1.0 : -1.0;
    return f;
  }

  const Vec<Dim>& size() const { return size_; }

 private:
  bool walled(int a) const { return !(periodic_ & (1u << a)); }
  // How far x lies beyond the nearer of axis a's two walls (negative inside).
  double excess(const Vec<Dim>& x, int a) const { return std::abs(x[a] - 0.5 * size_[a]) - 0.5 * size_[a]; }
  // +1 towards the high wall, -1 towards the low one (the low one at the centre).
  double side(const Vec<Dim>& x, int a) const { return x[a] > 0.5 * size_[a] ? 1.0 : -1.0; }

  Vec<Dim> size_;
  unsigned periodic_;
};

// The tank of a case (tank_shapes.cpp): the box of [tank], periodic along walls.periodic
// (tank.shape = "box" without baffles: BoxTank, what every run had before issue 55), the cylinder
// inscribed in it (CylinderTank, cylinder_tank.hpp) or the box with its baffles (BaffledTank,
// baffled_tank.hpp).
template <int Dim> std::unique_ptr<TankGeometry<Dim>> make_tank_geometry(const Config& cfg);

} // namespace sloshsph

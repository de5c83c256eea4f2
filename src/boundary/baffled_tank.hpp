#pragma once
// The box of [tank] with baffles as a TankGeometry ([[tank.baffles]], issue 55): the liquid's
// domain is the box minus thin vertical plates across the whole tank, each normal to x and
// pierced by at most one rectangular opening. Exact everywhere: inside the liquid the distance is
// the smaller of the box's and the plates' (a plate is a product of an x interval and the plane
// minus its opening, whose distance is exact); outside, the liquid's closure is a union of boxes
// (the compartments between the plates and the openings through them), so the distance is the
// smallest distance to one of them. No periodic axes; not a box, so it needs dummy walls.
#include "boundary/geometry.hpp"

#include <vector>

namespace sloshsph {

// One plate: the faces x0 < x1 (m) and the opening lo < hi along the lateral axes (1 .. Dim - 1:
// z in 2D, y and z in 3D; the x entries are unused), clipped to the box by the tank.
template <int Dim> struct Plate {
  double x0 = 0, x1 = 0;
  bool open = false;
  Vec<Dim> lo = Vec<Dim>::Zero(), hi = Vec<Dim>::Zero();
};

template <int Dim> class BaffledTank final : public TankGeometry<Dim> {
 public:
  // The box [0, size] and its plates, in increasing x, inside the box and apart.
  BaffledTank(const Vec<Dim>& size, std::vector<Plate<Dim>> plates);

  // Strictly inside the box and outside every (closed) plate.
  bool inside(const Vec<Dim>& x) const override;
  double signed_distance(const Vec<Dim>& x) const override;
  Vec<Dim> normal(const Vec<Dim>& x) const override;
  double volume() const override { return volume_below(size_[z_axis<Dim>], 1.0); }
  // factor times the box's volume below z less the plates' (each its thickness times its
  // cross-section below z, the opening's part taken out).
  double volume_below(double z, double factor) const override;
  BoundingBox<Dim> bounding_box() const override { return {Vec<Dim>::Zero(), size_}; }
  unsigned periodic() const override { return 0; }
  bool is_box() const override { return false; }
  bool put_back(Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) const override {
    return reflect_inside(*this, x, u, margin, depth);
  }

  const std::vector<Plate<Dim>>& plates() const { return plates_; }

 private:
  // The point of plate p nearest to x (x itself inside the plate).
  Vec<Dim> nearest_on_plate(const Plate<Dim>& p, const Vec<Dim>& x) const;
  // Outside the liquid's closure: the nearest point of it (x itself when x is in the closure).
  Vec<Dim> nearest_in_liquid(const Vec<Dim>& x) const;
  // In the liquid's closure: the signed distance (<= 0) and the outward normal of the nearest wall.
  double inner_distance(const Vec<Dim>& x, Vec<Dim>* n) const;

  BoxTank<Dim> box_;
  Vec<Dim> size_;
  std::vector<Plate<Dim>> plates_;
  std::vector<BoundingBox<Dim>> pieces_; // the compartments and the openings: the liquid's closure
};

} // namespace sloshsph

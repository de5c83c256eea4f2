#pragma once
// A tank with baffles as a TankGeometry ([[tank.baffles]], issue 55): the liquid's domain is a
// base tank, the box of [tank] or the horizontal cylinder inscribed in it, minus thin vertical
// plates across the whole tank, each normal to x and pierced by at most one rectangular opening.
// Inside the liquid the distance is exact: the smaller of the base's and the plates' (a plate is a
// product of an x interval and the plane minus its opening, whose distance is exact). Outside, in
// the box the liquid's closure is a union of boxes (the compartments between the plates and the
// openings through them), so the distance is exact too, the smallest distance to one of them; in
// the cylinder it is the larger of the distance beyond the curved wall and the depth inside a
// plate, exact but where both are positive (there a lower bound: the dummy walls' band then holds
// a few points more, which no liquid particle reaches). No periodic axes; not a box, so it needs
// dummy walls or, in a box whose plates are all closed, moving images (faces_near).
#include "boundary/cylinder_tank.hpp"
#include "boundary/geometry.hpp"
#include "neighbours/plate_view.hpp"

#include <cstdint>
#include <memory>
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
  // The same in a horizontal cylinder (the plates clipped to its bounding box).
  BaffledTank(std::unique_ptr<CylinderTank<Dim>> cylinder, std::vector<Plate<Dim>> plates);

  // Strictly inside the box and outside every (closed) plate.
  bool inside(const Vec<Dim>& x) const override;
  double signed_distance(const Vec<Dim>& x) const override;
  Vec<Dim> normal(const Vec<Dim>& x) const override;
  double volume() const override { return volume_below(size_[z_axis<Dim>], 1.0); }
  // factor times the base's volume below z less the plates' (in the box each its thickness times
  // its cross-section below z, the opening's part taken out; in the cylinder the same cut by the
  // circle, by 16-point Gauss-Legendre quadrature across the thickness).
  double volume_below(double z, double factor) const override;
  BoundingBox<Dim> bounding_box() const override { return {Vec<Dim>::Zero(), size_}; }
  // The base's curved wall (null in a box).
  const CylinderTank<Dim>* cylinder() const { return cylinder_.get(); }
  unsigned periodic() const override { return 0; }
  bool is_box() const override { return false; }
  bool put_back(Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) const override {
    return reflect_inside(*this, x, u, margin, depth);
  }

  const std::vector<Plate<Dim>>& plates() const { return plates_; }

  // With closed plates only (none has an opening; false otherwise, and in the cylinder), the
  // faces near x for moving images: along x the nearer wall of x's compartment (the box's end
  // walls or the plates' faces), laterally the box's, as in a box. Ids: the box's 0 .. 2 Dim - 1
  // (as BoxTank), then plate p's low face 2 Dim + 2 p and high face 2 Dim + 2 p + 1. An opening's
  // rim is a convex edge, which mirrors nothing: tried and measured, not built
  // (docs/notes/wall_models.md, "Moving images and baffles").
  bool faces_near(const Vec<Dim>& x, double reach, NearFaces<Dim>& out) const override;
  WallFace<Dim> face(int id, const Vec<Dim>& x) const override;
  // The side of a plate that the images across face id stand for (PlateView's wall_label): 0 for
  // a face of the box, -(p + 1) for plate p's low face, p + 1 for its high face.
  std::int8_t plate_side(int id) const;
  // No plate has an opening (after clipping to the box).
  bool closed() const { return closed_; }

 private:
  void build(); // checks the plates, clips their openings, lays out pieces_
  // The point of plate p nearest to x (x itself inside the plate).
  Vec<Dim> nearest_on_plate(const Plate<Dim>& p, const Vec<Dim>& x) const;
  // Outside the liquid's closure: the nearest point of it (x itself when x is in the closure).
  Vec<Dim> nearest_in_liquid(const Vec<Dim>& x) const;
  // In the liquid's closure: the signed distance (<= 0) and the outward normal of the nearest wall.
  double inner_distance(const Vec<Dim>& x, Vec<Dim>* n) const;
  // In the cylinder: the distance from x to the liquid's closure (0 in it, a lower bound where x
  // is beyond the curved wall and inside a plate) and the direction away from it.
  double outer_distance(const Vec<Dim>& x, Vec<Dim>* away) const;
  // The tank the plates stand in: the cylinder, or the box.
  const TankGeometry<Dim>& base() const { return cylinder_ ? static_cast<const TankGeometry<Dim>&>(*cylinder_) : box_; }

  BoxTank<Dim> box_;
  std::unique_ptr<CylinderTank<Dim>> cylinder_;
  Vec<Dim> size_;
  std::vector<Plate<Dim>> plates_;
  std::vector<BoundingBox<Dim>> pieces_; // the compartments and the openings: the liquid's closure
  bool closed_ = true;
};

// The plates as PlateView reads them (neighbours/plate_view.hpp): the faces, and the openings'
// lateral bounds extended to -inf / inf where they reach the box (open beyond its walls, whose
// own wall particles are seen through them); 0 and 0 for a closed plate. Shared by the wall models
// that make plates opaque (dummy walls, moving images).
template <int Dim> struct PlateArrays {
  int n = 0;
  std::vector<double> x0, x1, lo, hi; // lo, hi: Dim entries per plate (the x entry unused)

  explicit PlateArrays(const BaffledTank<Dim>& tank); // at most 127 plates (int8 labels)
  PlateArrays() = default;
  // x's lateral coordinates lie strictly inside plate p's (extended) opening.
  bool in_opening(const Vec<Dim>& x, int p) const {
    for (int a = 1; a < Dim; ++a)
      if (!(x[a] > lo[p * Dim + a] && x[a] < hi[p * Dim + a])) return false;
    return true;
  }
  // The view over them for a wall range from wall_begin with these labels; reach: 2 l.
  PlateView<Dim> view(std::size_t wall_begin, const std::int8_t* labels, double reach) const {
    return {n, x0.data(), x1.data(), lo.data(), hi.data(), wall_begin, labels, reach};
  }
};

} // namespace sloshsph

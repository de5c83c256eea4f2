#pragma once
// A horizontal circular cylinder as a TankGeometry (tank.shape = "cylinder", issue 55): the one
// inscribed in the box of [tank], diameter L = D, centre (R, R) in the x-z plane, axis along y
// from y = 0 to W with flat end walls in 3D; in 2D the disc of the x-z plane. Exact: the signed
// distance is that of the disc (2D) or of the capped cylinder (3D), the volume below a height that
// of the circular segment. No periodic axes; not a box, so it needs dummy walls.
#include "boundary/geometry.hpp"

namespace sloshsph {

template <int Dim> class CylinderTank final : public TankGeometry<Dim> {
 public:
  // radius R > 0; width W > 0 (3D: the cylinder's length along y; unused in 2D).
  CylinderTank(double radius, double width);

  bool inside(const Vec<Dim>& x) const override;
  double signed_distance(const Vec<Dim>& x) const override;
  Vec<Dim> normal(const Vec<Dim>& x) const override;
  double volume() const override;
  // factor W A(h) (3D; factor A(h) in 2D), A(h) = R^2 acos((R - h) / R) - (R - h) sqrt(h (2R - h))
  // the circular segment of height h = z clamped to [0, 2R].
  double volume_below(double z, double factor) const override;
  BoundingBox<Dim> bounding_box() const override;
  unsigned periodic() const override { return 0; }
  bool is_box() const override { return false; }
  bool put_back(Vec<Dim>& x, Vec<Dim>& u, double margin, double depth) const override {
    return reflect_inside(*this, x, u, margin, depth);
  }

  // Face 0 is the curved wall, faces 1 and 2 (3D) the end walls y = 0 and y = W.
  bool faces_near(const Vec<Dim>& x, double reach, NearFaces<Dim>& out) const override;
  WallFace<Dim> face(int id, const Vec<Dim>& x) const override;
  double radius() const { return R_; }

 private:
  // x - c in the x-z plane, and the distances beyond the curved wall (rho - R) and, in 3D,
  // beyond the nearer end wall (|y - W/2| - W/2); negative inside.
  Vec<2> radial(const Vec<Dim>& x) const;
  double end_excess(const Vec<Dim>& x) const;

  double R_, W_;
};

} // namespace sloshsph

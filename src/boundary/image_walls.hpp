#pragma once
// Moving mirror images (walls.model = "image"; issue 55): the mirror ghosts' construction for
// curved walls. A fluid particle (owned or halo) closer than `reach` to k faces of the walls
// (TankGeometry::faces_near: a box's planes, a cylinder's curved wall and end walls, an STL mesh's
// smooth patches) has 2^k - 1 images: its reflections across the tangent planes of those faces at
// its nearest points, alone and combined, as a box's edge and corner images are. The images move
// with their sources (a tangent point slides along a curved wall), carry the source's state
// reflected, with the mirror ghosts' rules (the hydrostatic correction in g_eff, the free-surface
// rule, scheme.wall_suction and scheme.min_pressure), and across a curved face the source's volume
// and mass times the Jacobian of the reflection: a concave wall spreads the images apart, and
// without it the kernel behind the wall would be less full than the liquid.
//
// Why a third model: dummy walls, fixed in the tank frame, let the density diffusion and the
// shifting swell the liquid next to them under lateral or turning motion
// (docs/notes/tank_shapes.md); images move with the liquid's layer, as the mirror ghosts do, whose
// box they reproduce. Closed baffles in a box: each plate face's images stand for that side of the
// plate (PlateView's labels, neighbours/plate_view.hpp), so that those of a plate thinner than the
// reach, which lie among the other side's liquid, are seen from their own side only; each
// compartment is then the box it bounds, mirror ghosts and all. Not for a plate with an opening
// (its rim is a convex edge, which mirrors nothing), a cylinder with baffles, periodic axes:
// refused.
//
// Determinism: each image is written from its source alone, in source order.
#include "boundary/baffled_tank.hpp"
#include "boundary/geometry.hpp"
#include "boundary/walls.hpp"
#include "core/config.hpp"
#include "core/types.hpp"
#include "particles/particles.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace sloshsph {

template <int Dim> class ImageWalls final : public WallModel<Dim> {
 public:
  // The images of the tank of `cfg` (make_tank_geometry, kept for the run); throws
  // std::invalid_argument for a tank whose faces are not known (baffles with an opening or in a
  // cylinder, periodic axes).
  explicit ImageWalls(const Config& cfg);

  void make_ghosts(Particles<Dim>& P, double reach) const override;
  std::size_t count_images(const Particles<Dim>& P, double reach) const override;
  void move_ghosts(Particles<Dim>& P) const override;
  void update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const override;
  void update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const override;
  void update_surface(Particles<Dim>& P) const override;
  void update_shifting(Particles<Dim>& P) const override;
  // Within l of a curved face the normal component of du is removed, as at a free surface: the
  // images across a curved face are not the liquid's mirror, and a shifting velocity into or
  // away from the wall there feeds energy into the liquid at rest (docs/notes/wall_models.md).
  // Plane faces keep the mirror ghosts' rule (nothing removed). Each source's images in order.
  void constrain_shifting(Particles<Dim>& P) const override;
  bool no_slip() const override { return no_slip_; }
  // Across a concave curved face an image moves faster than its source (by (R + d) / (R - d) at
  // a circle): the largest singular value of the images' derivative at the last make_ghosts, with
  // a tenth more for the change while the list is reused; 1 across planes.
  double image_stretch() const override { return stretch_; }
  // A baffled box's plates, opaque to the kernel, with each image's side (0: of no plate face).
  const PlateView<Dim>* plate_view() const override { return plates_.n ? &view_ : nullptr; }

  using Mat = Eigen::Matrix<double, Dim, Dim>;
  // The image's linear part (the product of its reflections) and volume factor, by wall index
  // g - wall_begin() (for tests).
  const Mat& reflection(std::size_t k) const { return R_[k]; }
  double volume_factor(std::size_t k) const { return J_[k]; }

 private:
  // Which faces of its source an image reflects across: the source's faces at the build, and the
  // bits of those taken.
  struct Image {
    std::array<int, 3> face{-1, -1, -1};
    int count = 0;
    unsigned combo = 0;
    bool flat = true;                      // every face taken is a plane
    std::array<std::uint32_t, 3> pieces{}; // the faces' candidate pieces in pieces_ (a mesh's)
  };
  // The image of x across the faces of `im` (their tangent planes seen from x); R its linear part.
  Vec<Dim> place(const Vec<Dim>& x, const Image& im, Mat* R) const;
  // The derivative of place at x, by central differences of step h_.
  Mat derivative(const Vec<Dim>& x, const Image& im) const;
  // Every image at its source's image now, with R_ and J_ (|det| of the derivative, 1 across
  // planes); with `stretch`, the largest singular value of the derivatives plus a tenth, or 1.
  void place_images(Particles<Dim>& P, double* stretch) const;

  std::unique_ptr<TankGeometry<Dim>> geometry_;
  double l_, rho0_, c0_, h_;
  ImagePressure pressure_; // the mirror ghosts' pressure rules (walls.hpp)
  bool no_slip_, no_slip_continuity_;
  mutable std::vector<Image> images_; // by g - wall_begin()
  // Per source face at the last make_ghosts: the pieces that can hold the nearest point while the
  // list is reused (TankGeometry::face_pieces, with the half skin and the difference step as slack).
  mutable std::vector<std::vector<std::uint32_t>> pieces_;
  mutable std::vector<Mat> R_;
  mutable std::vector<double> J_;
  mutable double stretch_ = 1.0;
  // A baffled box's plates (none: n = 0), the side label of each image of the last make_ghosts
  // (that of the plate face it is taken across, 0 for none) and the view over them.
  PlateArrays<Dim> plates_;
  std::vector<std::int8_t> face_side_; // by face id: BaffledTank::plate_side
  mutable std::vector<std::int8_t> wall_label_;
  mutable PlateView<Dim> view_;
};

} // namespace sloshsph

#include "boundary/image_walls.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace sloshsph {

template <int Dim> ImageWalls<Dim>::ImageWalls(const Config& cfg)
    : geometry_(make_tank_geometry<Dim>(cfg)), l_(cfg.l()), rho0_(cfg.fluid.rho0), c0_(cfg.scheme.c0),
      h_(0.25 * cfg.dr()), pressure_{cfg.fluid.rho0, cfg.scheme.c0, cfg.scheme.min_pressure,
                                     cfg.scheme.ghost_tension_at_surface, cfg.scheme.wall_suction},
      no_slip_(cfg.walls == WallType::NoSlip), no_slip_continuity_(cfg.scheme.no_slip_continuity) {
  NearFaces<Dim> probe;
  if (!geometry_->faces_near(geometry_->bounding_box().lo, 0.0, probe))
    throw std::invalid_argument(
        "walls.model = \"image\" needs a tank of known faces (a box, a box whose baffles have no "
        "opening, a cylinder or an STL mesh) without periodic axes; other baffles need walls.model = \"dummy\"");
  if (const auto* baffled = dynamic_cast<const BaffledTank<Dim>*>(geometry_.get())) {
    plates_ = PlateArrays<Dim>(*baffled);
    for (int id = 0; id < 2 * Dim + 2 * plates_.n; ++id) face_side_.push_back(baffled->plate_side(id));
  }
}

template <int Dim> Vec<Dim> ImageWalls<Dim>::place(const Vec<Dim>& x, const Image& im, Mat* R) const {
  Vec<Dim> y = x;
  if (R) R->setIdentity();
  for (int k = 0; k < im.count; ++k) {
    if (!(im.combo & (1u << k))) continue;
    const WallFace<Dim> f = geometry_->face(im.face[k], x, pieces_[im.pieces[k]]);
    y -= (2.0 * (y - f.point).dot(f.normal)) * f.normal; // across the tangent plane at x's nearest point
    if (R) *R = (Mat::Identity() - 2.0 * f.normal * f.normal.transpose()) * *R;
  }
  return y;
}

template <int Dim> typename ImageWalls<Dim>::Mat ImageWalls<Dim>::derivative(const Vec<Dim>& x, const Image& im) const {
  Mat D;
  for (int a = 0; a < Dim; ++a) {
    Vec<Dim> lo = x, hi = x;
    lo[a] -= h_;
    hi[a] += h_;
    D.col(a) = (place(hi, im, nullptr) - place(lo, im, nullptr)) / (2 * h_);
  }
  return D;
}

template <int Dim> std::size_t ImageWalls<Dim>::count_images(const Particles<Dim>& P, double reach) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    NearFaces<Dim> nf;
    geometry_->faces_near(P.r[i], reach, nf);
    n += (std::size_t{1} << nf.count) - 1;
  }
  return n;
}

template <int Dim> void ImageWalls<Dim>::make_ghosts(Particles<Dim>& P, double reach) const {
  const std::size_t n = P.wall_begin(); // the owned particles and the halo are sources
  std::vector<NearFaces<Dim>> near(n);
  std::vector<std::array<std::vector<std::uint32_t>, 3>> pieces(n);
  // A source moves less than half the skin before the next make_ghosts; the volume factor looks h
  // further.
  const double slack = 0.5 * (reach - l_) + h_;
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i) {
    geometry_->faces_near(P.r[i], reach, near[i]);
    for (int k = 0; k < near[i].count; ++k) geometry_->face_pieces(near[i].face[k].id, P.r[i], slack, pieces[i][k]);
  }
  std::size_t count = 0;
  for (const NearFaces<Dim>& nf : near) count += (std::size_t{1} << nf.count) - 1;
  pieces_.assign(1, {}); // entry 0: none (the analytic shapes)
  P.resize(n + count);
  images_.assign(count, Image{});
  R_.assign(count, Mat::Identity());
  J_.assign(count, 1.0);
  std::size_t g = n;
  for (std::size_t i = 0; i < n; ++i) {
    const NearFaces<Dim>& nf = near[i];
    std::array<std::uint32_t, 3> at{0, 0, 0};
    for (int k = 0; k < nf.count; ++k)
      if (!pieces[i][k].empty()) {
        at[k] = static_cast<std::uint32_t>(pieces_.size());
        pieces_.push_back(std::move(pieces[i][k]));
      }
    for (unsigned c = 1; c < (1u << nf.count); ++c) {
      Image& im = images_[g - n];
      im.count = nf.count;
      im.combo = c;
      im.pieces = at;
      for (int k = 0; k < nf.count; ++k) {
        im.face[k] = nf.face[k].id;
        if ((c & (1u << k)) && !nf.face[k].flat) im.flat = false;
      }
      P.id[g] = P.id[i];
      P.order[g] = image_order(P.order[i], c);
      P.source[g] = i;
      P.flip[g] = 0; // no axis is mirrored as such: the reflection is R_
      P.kind[g] = WallImage;
      ++g;
    }
  }
  place_images(P, &stretch_);
  if (plates_.n) { // an image stands for the side of the plate face it is taken across
    wall_label_.assign(count, 0);
    for (std::size_t k = 0; k < count; ++k) {
      const Image& im = images_[k];
      for (int f = 0; f < im.count; ++f)
        if ((im.combo & (1u << f)) && face_side_[im.face[f]]) wall_label_[k] = face_side_[im.face[f]];
    }
    view_ = plates_.view(n, wall_label_.data(), 2 * l_);
  }
}

template <int Dim> void ImageWalls<Dim>::move_ghosts(Particles<Dim>& P) const { place_images(P, nullptr); }

template <int Dim> void ImageWalls<Dim>::place_images(Particles<Dim>& P, double* stretch) const {
  const std::size_t w0 = P.wall_begin();
  double s2 = 1.0; // the largest squared singular value of the derivatives
#pragma omp parallel for schedule(static) reduction(max : s2)
  for (std::size_t g = w0; g < P.size(); ++g) {
    const Vec<Dim> s = P.r[P.source[g]];
    const Image& im = images_[g - w0];
    P.r[g] = place(s, im, &R_[g - w0]);
    J_[g - w0] = 1.0;
    if (im.flat) continue;
    const Mat D = derivative(s, im);
    const double J = std::abs(D.determinant());
    if (std::isfinite(J) && J > 0) J_[g - w0] = J;
    if (stretch)
      s2 = std::max(
          s2, Eigen::SelfAdjointEigenSolver<Mat>(D.transpose() * D, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
  }
  if (stretch) *stretch = s2 > 1.0 ? 1.1 * std::sqrt(s2) : 1.0;
}

template <int Dim> void ImageWalls<Dim>::update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const {
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) {
    const std::size_t s = P.source[g];
    const Mat& R = R_[g - w0];
    const int k = std::popcount(images_[g - w0].combo);
    // As MirrorWalls::update_state (walls.hpp), with the reflection R for the mirrored axes:
    // no-slip reverses the velocity once per face, the inviscid terms see the free-slip image.
    const Vec<Dim> u_slip = R * P.u[s];
    P.u[g] = no_slip_ ? Vec<Dim>((k % 2 ? -1.0 : 1.0) * P.u[s]) : u_slip;
    P.u_inviscid[g] = no_slip_continuity_ ? P.u[g] : u_slip;
    const Vec<Dim> g_eff = f.turning ? f.at(0.5 * (P.r[g] + P.r[s])) : f.g;
    double dp = 0; // axis by axis, as the mirror ghosts sum it (their unmirrored axes add nothing)
    for (int a = 0; a < Dim; ++a)
      if (P.r[g][a] != P.r[s][a]) dp += rho0_ * g_eff[a] * (P.r[g][a] - P.r[s][a]);
    pressure_(P.p[s], P.rho[s], P.free_surface[s], dp, P.p[g], P.rho[g]);
    P.m[g] = J_[g - w0] * P.m[s];
    P.V[g] = J_[g - w0] * P.V[s];
  }
}

template <int Dim> void ImageWalls<Dim>::update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const {
  const Vec<Dim> grad_h_uniform = rho0_ * f.g / (c0_ * c0_);
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) {
    const std::size_t s = P.source[g];
    const Vec<Dim> grad_h = f.turning ? Vec<Dim>(rho0_ * f.at(0.5 * (P.r[g] + P.r[s])) / (c0_ * c0_)) : grad_h_uniform;
    P.grad_rho[g] = R_[g - w0] * (P.grad_rho[s] - grad_h) + grad_h; // the reflected perturbation
    P.normD[g] = P.normD[s];
    P.lambda[g] = P.lambda[s];
  }
}

template <int Dim> void ImageWalls<Dim>::update_surface(Particles<Dim>& P) const {
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) {
    const std::size_t s = P.source[g];
    P.normal[g] = R_[g - w0] * P.normal[s];
    P.free_surface[g] = P.free_surface[s];
  }
}

template <int Dim> void ImageWalls<Dim>::update_shifting(Particles<Dim>& P) const {
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) P.du[g] = R_[g - w0] * P.du[P.source[g]];
}

template <int Dim> void ImageWalls<Dim>::constrain_shifting(Particles<Dim>& P) const {
  const std::size_t w0 = P.wall_begin();
  for (std::size_t g = w0; g < P.size(); ++g) {
    const Image& im = images_[g - w0];
    const std::size_t s = P.source[g];
    if (im.flat || std::popcount(im.combo) != 1 || s >= P.n_owned) continue; // one curved face
    // Across one face the image is the source moved 2 d along the face's normal.
    const Vec<Dim> across = P.r[s] - P.r[g];
    const double two_d = across.norm();
    if (!(two_d > 0 && two_d < 2 * l_)) continue;
    const Vec<Dim> n = across / two_d;
    P.du[s] -= P.du[s].dot(n) * n;
  }
}

template <int Dim> std::unique_ptr<WallModel<Dim>> make_image_walls(const Config& cfg) {
  return std::make_unique<ImageWalls<Dim>>(cfg);
}

template class ImageWalls<2>;
template class ImageWalls<3>;
template std::unique_ptr<WallModel<2>> make_image_walls<2>(const Config&);
template std::unique_ptr<WallModel<3>> make_image_walls<3>(const Config&);

} // namespace sloshsph

// The surface pass of DeltaLesSph (docs/notes/free_surface_shifting.md): normals, free-surface
// flags and the free-surface treatment of du, in double, on the pair kernels' walk over each row
// (neighbours/support_row.hpp: the same pairs within l, in row order).
#include "scheme/delta_les_sph.hpp"

#include <cmath>

namespace sloshsph {

// Free-surface detection (docs/scheme.md, section 3.2, after Marrone et al. 2010 and Sun et al. 2019)
// and the shifting velocity (9) with its free-surface treatment.
template <int Dim> void DeltaLesSph<Dim>::surface_pass(Particles<Dim>& P, const WallModel<Dim>& walls) {
  plates_ = walls.plate_view();
  const std::size_t n = P.n_owned;
  const double h = kernel_.h();
  // (a) normals n_i = -<grad lambda>^L_i / |.|, dropped where lambda is flat.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> s = Vec<Dim>::Zero();
    SupportRow<Dim> walk = support_row(P, i, k_.r2_min);
    double d[Dim], r2;
    for (unsigned j; walk.next(j, d, r2);) {
      const Vec<Dim> r_ji(d);
      const Vec<Dim> gradW = kernel_.F(std::sqrt(r2)) * r_ji;
      s += (P.lambda[j] - P.lambda[i]) * P.V[j] * gradW;
    }
    const Vec<Dim> grad_lambda = unpack(L_inv_[i]) * s;
    const double norm = grad_lambda.norm();
    P.normal[i] = norm * k_.l > 0.05 ? Vec<Dim>(-grad_lambda / norm) : Vec<Dim>::Zero();
  }
  // (b) free-surface flag: lambda below the surface threshold, or in the middle band with an
  // empty scan region (cone of half-angle 45 degrees, then the disc around r_i + h n_i).
  const double cos45 = std::sqrt(0.5);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double lam = P.lambda[i];
    bool fs = lam < k_.lam_surface;
    if (!fs && lam < k_.lam_interior && P.normal[i].squaredNorm() > 0) {
      fs = true;
      const Vec<Dim> T = P.r[i] + h * P.normal[i];
      SupportRow<Dim> walk = support_row(P, i, k_.r2_min);
      double d[Dim], r2;
      for (unsigned j; fs && walk.next(j, d, r2);) {
        const Vec<Dim> r_ji(d);
        const double r = std::sqrt(r2);
        if (r >= std::sqrt(2.0) * h) {
          if ((P.r[j] - T).norm() < h) fs = false;
        } else if (P.normal[i].dot(r_ji) / r > cos45) {
          fs = false;
        }
      }
    }
    P.free_surface[i] = fs ? 1 : 0;
  }
  // The halo and the ghosts need the flags and normals before the region test below.
  sync_->surface(P);
  walls.update_surface(P);
  // (c) the shifting velocity of the gradient pass, treated in the free-surface region as the
  // paper says after (9): its normal component is nullified, whatever its sign (each particle
  // reads only its own du: updating in place is safe).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> du = P.du[i];
    if (k_.shifting) {
      bool region = P.free_surface[i] != 0;
      bool aligned = true; // kappa = 1: no neighbouring surface normal deviates by > 15 degrees
      const Vec<Dim>& n_i = P.normal[i];
      const bool has_normal = n_i.squaredNorm() > 0;
      // The flagged neighbours within l, coincident ones too: only the distance matters here.
      SupportRow<Dim> walk = support_row(P, i, 0.0);
      const auto flagged = [&P](unsigned j) { return P.free_surface[j] != 0; };
      double d[Dim], r2;
      for (unsigned j; walk.next_if(flagged, j, d, r2);) {
        region = true;
        if (P.normal[j].squaredNorm() > 0 && has_normal && n_i.dot(P.normal[j]) < k_.cos_normal) aligned = false;
      }
      const bool fringe = P.lambda[i] < k_.lam_freeze;
      if (region) {
        if (fringe || (!has_normal && !k_.keep_inward)) {
          du.setZero(); // too truncated a kernel, or no surface direction to shift along
        } else if (!(k_.keep_inward && n_i.dot(du) < 0)) { // the diagnostic old rule keeps an inward du
          du = aligned ? Vec<Dim>(du - n_i * n_i.dot(du)) : Vec<Dim>::Zero(); // (I - n n) du, kappa
        }
      } else if (k_.freeze_outside && fringe) {
        du.setZero(); // an isolated fringe that the scan test did not flag
      }
    }
    P.du[i] = du;
  }
}

template void DeltaLesSph<2>::surface_pass(Particles<2>&, const WallModel<2>&);
template void DeltaLesSph<3>::surface_pass(Particles<3>&, const WallModel<3>&);

} // namespace sloshsph

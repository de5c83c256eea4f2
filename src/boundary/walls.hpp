#pragma once
// Wall treatment behind one interface (docs/scheme.md, section 5). The fluid scheme only sees neighbour
// particles in the wall range [wall_begin(), size()) with the same fields as fluid particles; how a
// wall method creates and fills them is its own business. A general-geometry method (fixed ghosts with
// interpolation, dummy particles) implements the same calls; make_wall_model (below) is the one
// place that chooses and builds the model of a case.
#include "boundary/geometry.hpp"
#include "core/config.hpp"
#include "core/types.hpp"
#include "neighbours/plate_view.hpp"
#include "particles/particles.hpp"
#include "physics/terms.hpp"
#include "tank/frame.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace sloshsph {

template <int Dim> class WallModel {
 public:
  virtual ~WallModel() = default;
  // Creates the ghost range from the owned and halo positions (when the neighbour list is
  // rebuilt): the images of every particle within `reach` of a boundary, in source order.
  virtual void make_ghosts(Particles<Dim>& P, double reach) const = 0;
  // The number of ghosts make_ghosts would create at `reach` from the owned positions now.
  virtual std::size_t count_images(const Particles<Dim>& P, double reach) const = 0;
  // Moves the existing ghosts with their sources (while the neighbour list is reused): the same
  // ghosts, in the same order, at the positions make_ghosts would give them, bit for bit.
  virtual void move_ghosts(Particles<Dim>& P) const = 0;
  // Fills the wall range's u, u_inviscid, rho, p, V, m from their sources; f is the frame's body
  // force (a uniform g_eff, implicitly, for a tank that does not turn), which the hydrostatic
  // correction takes without Coriolis, f.at(r). u is what the viscous terms see (the wall
  // condition), u_inviscid what the inviscid terms see (the impermeable wall's; the no-slip u with
  // scheme.no_slip_continuity).
  virtual void update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const = 0;
  // Fills grad_rho, normD, lambda after the gradient pass (G is not needed on ghosts).
  virtual void update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const = 0;
  // Fills normal and free_surface after the free-surface detection.
  virtual void update_surface(Particles<Dim>& P) const = 0;
  // Fills du after the shifting velocity is known.
  virtual void update_shifting(Particles<Dim>& P) const = 0;
  // The walls' condition on the owned particles' shifting velocity du, where the scheme makes it
  // (after the free-surface treatment, before update_shifting); none by default.
  virtual void constrain_shifting(Particles<Dim>& /*P*/) const {}
  virtual bool no_slip() const = 0;
  // The most a ghost moves per unit of its source's displacement (1: a mirror image), which the
  // neighbour list's reuse allows for (NeighbourList::valid).
  virtual double image_stretch() const { return 1.0; }
  // The tank's plates that hide pairs from each other (neighbours/plate_view.hpp), valid for the
  // wall range of the last make_ghosts; null where no plate does (the default).
  virtual const PlateView<Dim>* plate_view() const { return nullptr; }
};

// The pressure and density of a wall image (the mirror ghosts' rules, docs/scheme.md, section 5),
// from its source's p_s, rho_s and free-surface flag and the hydrostatic correction
// dp = rho0 g_eff . (r_g - r_s). For a free-surface source a correction that would lower the
// image's pressure is dropped (unless ghost_tension_at_surface): liquid in contact with air holds
// on to no wall, and extrapolating its p ~ 0 into a hydrostatic tension behind the wall would pull
// splashes onto the walls (docs/verification.md). With a finite scheme.min_pressure the image
// carries the source's density plus the correction, and its pressure comes from the same cut
// state equation (3); else p_s + dp, kept >= 0 with scheme.wall_suction = false
// (docs/notes/wall_suction.md), and the density from the inverse of (3). MirrorWalls and
// ImageWalls (image_walls.hpp) say it here once.
struct ImagePressure {
  double rho0, c0, p_min;
  bool tension_at_surface, suction;
  void operator()(double p_s, double rho_s, bool free_surface_s, double dp, double& p, double& rho) const {
    if (!tension_at_surface && free_surface_s && dp < 0) dp = 0;
    if (std::isfinite(p_min)) {
      rho = rho_s + dp / (c0 * c0);
      p = terms::pressure(rho, rho0, c0, p_min);
    } else {
      p = p_s + dp;
      if (!suction && p < 0) p = 0;
      rho = rho0 + p / (c0 * c0);
    }
  }
};

// No walls at all: an unbounded patch of fluid (conservation tests, free drops).
template <int Dim> class NoWalls final : public WallModel<Dim> {
 public:
  void make_ghosts(Particles<Dim>& P, double) const override { P.resize(P.wall_begin()); }
  std::size_t count_images(const Particles<Dim>&, double) const override { return 0; }
  void move_ghosts(Particles<Dim>&) const override {}
  void update_state(Particles<Dim>&, const BodyForce<Dim>&) const override {}
  void update_gradients(Particles<Dim>&, const BodyForce<Dim>&) const override {}
  void update_surface(Particles<Dim>&) const override {}
  void update_shifting(Particles<Dim>&) const override {}
  bool no_slip() const override { return false; }
};

// Mirror ghosts across the six (four in 2D) walls of the box [0, size], with edge and corner
// images: a particle within `reach` of k boundaries gets 2^k - 1 images. An axis in `periodic`
// has no walls: its images are copies shifted by the period, with the source's state unchanged
// (flip keeps only the mirrored axes; kind says PeriodicImage, so its pairs are fluid pairs).
// no_slip_continuity (a diagnostic): the inviscid terms see the no-slip image's velocity too.
template <int Dim> class MirrorWalls final : public WallModel<Dim> {
 public:
  MirrorWalls(const Vec<Dim>& box, WallType type, double rho0, double c0, bool ghost_tension_at_surface = false,
              unsigned periodic = 0, bool wall_suction = true,
              double min_pressure = -std::numeric_limits<double>::infinity(), bool no_slip_continuity = false)
      : box_(box), no_slip_(type == WallType::NoSlip), rho0_(rho0),
        c0_(c0), pressure_{rho0, c0, min_pressure, ghost_tension_at_surface, wall_suction},
        no_slip_continuity_(no_slip_continuity), periodic_(periodic) {}

  std::size_t count_images(const Particles<Dim>& P, double reach) const override {
    return count_images(P, reach, P.n_owned);
  }

  void make_ghosts(Particles<Dim>& P, double reach) const override {
    const std::size_t n = P.wall_begin(); // the owned particles and the halo (MPI) are sources
    // Count first so the wall range is allocated once, then fill in source order (deterministic).
    P.resize(n + count_images(P, reach, n));
    std::size_t g = P.wall_begin();
    for (std::size_t i = 0; i < n; ++i) {
      const Near nw = near_walls(P.r[i], reach);
      const unsigned combos = 1u << nw.count;
      for (unsigned c = 1; c < combos; ++c) {
        unsigned mask = 0;
        Vec<Dim> x = P.r[i];
        for (int k = 0; k < nw.count; ++k) {
          if (!(c & (1u << k))) continue;
          const int a = nw.axis[k];
          if (periodic_ & (1u << a)) {
            x[a] = shift(x[a], a, nw.wall[k] > 0); // the copy one period away
          } else {
            mask |= 1u << a;
            x[a] = mirror(x[a], nw.wall[k]); // mirror across the wall plane
          }
        }
        P.id[g] = P.id[i];
        P.order[g] = image_order(P.order[i], c);
        P.r[g] = x;
        P.source[g] = i;
        P.flip[g] = mask;
        P.kind[g] = mask ? WallImage : PeriodicImage;
        ++g;
      }
    }
  }

  // A source stays on the side of the box it was on at the build (it moves less than half the
  // skin, the box is wider than twice the reach), so the nearer boundary is the one of make_ghosts;
  // along a periodic axis the ghost's old offset from its source tells the direction of the shift.
  void move_ghosts(Particles<Dim>& P) const override {
#pragma omp parallel for schedule(static)
    for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
      const Vec<Dim>& s = P.r[P.source[g]];
      Vec<Dim> x = s;
      for (int a = 0; a < Dim; ++a) {
        const bool high = box_[a] - s[a] < s[a]; // make_ghosts takes the low wall when d_lo <= d_hi
        if (P.flip[g] & (1u << a)) {
          x[a] = mirror(s[a], high ? box_[a] : 0.0);
        } else if ((periodic_ & (1u << a)) && std::abs(P.r[g][a] - s[a]) > 0.5 * box_[a]) {
          x[a] = shift(s[a], a, P.r[g][a] < s[a]);
        }
      }
      P.r[g] = x;
    }
  }

  void update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const override {
#pragma omp parallel for schedule(static)
    for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
      const std::size_t s = P.source[g];
      const unsigned mask = P.flip[g];
      // Free-slip reflects the normal components; no-slip reverses the whole velocity once per
      // wall, so the mean of a fluid-ghost pair vanishes on every wall (also at edges/corners).
      // The free-slip image also serves the inviscid terms of no-slip walls: a wall at rest then
      // does no pressure work (docs/notes/blowup_investigation.md).
      const Vec<Dim> u_slip = reflect(P.u[s], mask);
      P.u[g] = no_slip_ ? (std::popcount(mask) % 2 ? -1.0 : 1.0) * P.u[s] : u_slip;
      P.u_inviscid[g] = no_slip_continuity_ ? P.u[g] : u_slip;
      // Hydrostatic correction with the effective gravity: p_g = p_s + rho0 g_eff . (r_g - r_s),
      // g_eff taken halfway between source and ghost (uniform unless the tank turns), under the
      // rules of ImagePressure. Only the mirrored axes count: a periodic shift carries the state
      // unchanged.
      if (mask) {
        const Vec<Dim> g_eff = f.turning ? f.at(0.5 * (P.r[g] + P.r[s])) : f.g;
        double dp = 0;
        for (int a = 0; a < Dim; ++a)
          if (mask & (1u << a)) dp += rho0_ * g_eff[a] * (P.r[g][a] - P.r[s][a]);
        pressure_(P.p[s], P.rho[s], P.free_surface[s], dp, P.p[g], P.rho[g]);
      } else {
        P.p[g] = P.p[s];
        P.rho[g] = P.rho[s];
      }
      P.m[g] = P.m[s];
      P.V[g] = P.V[s];
    }
  }

  void update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const override {
    // The density is the mirrored perturbation plus the continued hydrostatic field, so its
    // gradient is M (grad rho_s - grad rho_h) + grad rho_h with grad rho_h = rho0 g_eff / c0^2.
    const Vec<Dim> grad_h_uniform = rho0_ * f.g / (c0_ * c0_);
#pragma omp parallel for schedule(static)
    for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
      const std::size_t s = P.source[g];
      const unsigned mask = P.flip[g];
      const Vec<Dim> grad_h =
          f.turning ? Vec<Dim>(rho0_ * f.at(0.5 * (P.r[g] + P.r[s])) / (c0_ * c0_)) : grad_h_uniform;
      P.grad_rho[g] = reflect(P.grad_rho[s] - grad_h, mask) + grad_h;
      P.normD[g] = P.normD[s];
      P.lambda[g] = P.lambda[s];
    }
  }

  void update_surface(Particles<Dim>& P) const override {
#pragma omp parallel for schedule(static)
    for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
      const std::size_t s = P.source[g];
      P.normal[g] = reflect(P.normal[s], P.flip[g]);
      P.free_surface[g] = P.free_surface[s];
    }
  }

  void update_shifting(Particles<Dim>& P) const override {
#pragma omp parallel for schedule(static)
    for (std::size_t g = P.wall_begin(); g < P.size(); ++g) P.du[g] = reflect(P.du[P.source[g]], P.flip[g]);
  }

  bool no_slip() const override { return no_slip_; }
  unsigned periodic() const { return periodic_; }

  static Vec<Dim> reflect(Vec<Dim> v, unsigned mask) {
    for (int a = 0; a < Dim; ++a)
      if (mask & (1u << a)) v[a] = -v[a];
    return v;
  }

 private:
  // The images of the particles [0, n) within reach of a boundary.
  std::size_t count_images(const Particles<Dim>& P, double reach, std::size_t n) const {
    std::size_t n_ghost = 0;
    for (std::size_t i = 0; i < n; ++i) n_ghost += (std::size_t{1} << near_walls(P.r[i], reach).count) - 1;
    return n_ghost;
  }

  struct Near {
    int count = 0;
    std::array<int, 3> axis{};
    std::array<double, 3> wall{};
  };
  // At most one boundary per axis: the nearer one (the box is wider than 2 l in every direction).
  // A particle a little outside a periodic boundary (inside an RK stage) still finds its image.
  Near near_walls(const Vec<Dim>& x, double reach) const {
    Near nw;
    for (int a = 0; a < Dim; ++a) {
      const double d_lo = x[a], d_hi = box_[a] - x[a];
      if (d_lo < reach && d_lo <= d_hi) {
        nw.axis[nw.count] = a;
        nw.wall[nw.count] = 0.0;
        ++nw.count;
      } else if (d_hi < reach) {
        nw.axis[nw.count] = a;
        nw.wall[nw.count] = box_[a];
        ++nw.count;
      }
    }
    return nw;
  }

  static double mirror(double x, double wall) { return 2.0 * wall - x; }
  double shift(double x, int a, bool down) const { return down ? x - box_[a] : x + box_[a]; }

  Vec<Dim> box_;
  bool no_slip_;
  double rho0_, c0_;
  ImagePressure pressure_;
  bool no_slip_continuity_;
  unsigned periodic_;
};

// Dummy wall particles (walls.model = "dummy"): boundary/dummy_walls.hpp.
template <int Dim>
std::unique_ptr<WallModel<Dim>> make_dummy_walls(const Config& cfg, const TankGeometry<Dim>& geometry);
// Moving mirror images about the nearest wall point (walls.model = "image"): boundary/image_walls.hpp.
template <int Dim> std::unique_ptr<WallModel<Dim>> make_image_walls(const Config& cfg);

// The wall model of a case in its tank: with walls.model = "mirror" (the default), mirror ghosts
// across the walls of the box (none along a periodic axis), which need a box with a corner at the
// origin (another shape is refused); with "dummy", dummy particles in any tank; with "image",
// moving images in the case's own tank (a box, a cylinder or a mesh, without baffles).
template <int Dim>
std::unique_ptr<WallModel<Dim>> make_wall_model(const Config& cfg, const TankGeometry<Dim>& geometry) {
  if (cfg.wall_model == WallModelKind::Dummy) return make_dummy_walls<Dim>(cfg, geometry);
  if (cfg.wall_model == WallModelKind::Image) return make_image_walls<Dim>(cfg);
  const BoundingBox<Dim> box = geometry.bounding_box();
  if (!geometry.is_box() || box.lo != Vec<Dim>::Zero())
    throw std::invalid_argument("mirror walls need a box tank [0, L] x [0, W] x [0, D]");
  return std::make_unique<MirrorWalls<Dim>>(
      box.hi, cfg.walls, cfg.fluid.rho0, cfg.scheme.c0, cfg.scheme.ghost_tension_at_surface, geometry.periodic(),
      cfg.scheme.wall_suction, cfg.scheme.min_pressure, cfg.scheme.no_slip_continuity);
}

// The same in the case's own tank (make_tank_geometry).
template <int Dim> std::unique_ptr<WallModel<Dim>> make_wall_model(const Config& cfg) {
  return make_wall_model<Dim>(cfg, *make_tank_geometry<Dim>(cfg));
}

} // namespace sloshsph

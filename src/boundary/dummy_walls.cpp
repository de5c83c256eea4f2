#include "boundary/dummy_walls.hpp"

#include "boundary/baffled_tank.hpp"
#include "particles/initial_state.hpp"
#include "physics/terms.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloshsph {

template <int Dim> DummyWalls<Dim>::DummyWalls(const Config& cfg, const TankGeometry<Dim>& geometry)
    : kernel_(cfg.l()), l2_(cfg.l() * cfg.l()), rho0_(cfg.fluid.rho0), c0_(cfg.scheme.c0),
      p_min_(cfg.scheme.min_pressure), cell_volume_(0), no_slip_(cfg.walls == WallType::NoSlip),
      suction_(cfg.scheme.wall_suction), no_slip_continuity_(cfg.scheme.no_slip_continuity) {
  if (geometry.periodic()) throw std::invalid_argument("dummy walls do not handle periodic axes yet");
  const Lattice<Dim> lat = fill_lattice<Dim>(cfg, geometry);
  cell_volume_ = lat.cell_volume;
  const BoundingBox<Dim> box = geometry.bounding_box();
  const double l = cfg.l();
  // Per axis: the fluid lattice's coordinates inside the box, and layers at the same spacing
  // outside it from each face (the horizontal lattice, fitted to L, continues across the walls; the
  // vertical one leaves a gap of less than dr under the lid, where the lid's layers start).
  std::array<std::vector<double>, Dim> axis;
  for (int a = 0; a < Dim; ++a) {
    const double s = lat.spacing[a];
    const auto layers = static_cast<std::int64_t>(std::ceil(l / s)) + 1;
    for (std::int64_t k = layers - 1; k >= 0; --k) axis[a].push_back(box.lo[a] - (k + 0.5) * s);
    for (std::int64_t k = 0; k < lat.count[a]; ++k) axis[a].push_back(lat.coord(k, a));
    for (std::int64_t k = 0; k < layers; ++k) axis[a].push_back(box.hi[a] + (k + 0.5) * s);
  }
  // Every point outside the walls closer than l to them: any fluid particle inside the tank within
  // l of a point is closer than l to the walls too, so no deeper point is ever a neighbour. In a
  // tank that is not a box, also the points inside closer than fill_clearance to the walls, which
  // the fill leaves out: without them a curved wall or a baffle off the lattice leaves holes of up
  // to half a spacing between the liquid and the wall, which the liquid flows into (the wall is
  // then up to half a spacing inside the tank's surface, where the box's is on it).
  const bool band = !geometry.is_box();
  const double clearance = fill_clearance(lat);
  std::array<std::size_t, 3> n{1, 1, 1}, k{0, 0, 0};
  for (int a = 0; a < Dim; ++a) n[a] = axis[a].size();
  for (k[0] = 0; k[0] < n[0]; ++k[0])
    for (k[1] = 0; k[1] < n[1]; ++k[1])
      for (k[2] = 0; k[2] < n[2]; ++k[2]) {
        Vec<Dim> x;
        for (int a = 0; a < Dim; ++a) x[a] = axis[a][k[a]];
        const double d = geometry.signed_distance(x);
        const bool in = geometry.inside(x);
        if ((d > 0 && d < l && !in) || (band && in && d > -clearance)) x_.push_back(x);
      }
  label_.assign(x_.size(), 0);
  if (const auto* baffled = dynamic_cast<const BaffledTank<Dim>*>(&geometry)) {
    // Each side of a plate has wall particles of its own, labelled with the side, seen only from
    // it and filled from its own liquid (plate_view.hpp): the plate's (shared, the two sides'
    // pressures would be averaged and couple the compartments: in baffle_2d with a closed plate
    // both compartments' first mode then grew from 0.3 s on), and for a plate thinner than l the
    // face's layers past the far face to the depth l. Laterally every lattice point outside the
    // opening, the layers beyond the box included (the floor's and the lid's continuation); an
    // opening that reaches a wall of the box is open beyond it, where that wall's own particles
    // are seen through it.
    const std::vector<Plate<Dim>>& plates = baffled->plates();
    plates_ = PlateArrays<Dim>(*baffled);
    // The plate's own particles: the low side's, and the same places again for the high side.
    const std::size_t n_geometric = x_.size();
    for (std::size_t w = 0; w < n_geometric; ++w)
      for (int p = 0; p < plates_.n; ++p)
        if (x_[w][0] >= plates[p].x0 && x_[w][0] <= plates[p].x1 && !plates_.in_opening(x_[w], p)) {
          label_[w] = static_cast<std::int8_t>(-(p + 1));
          x_.push_back(x_[w]);
          label_.push_back(static_cast<std::int8_t>(p + 1));
        }
    std::array<std::size_t, 3> m{1, 1, 1}, c{0, 0, 0};
    for (int a = 1; a < Dim; ++a) m[a] = axis[a].size();
    for (int p = 0; p < plates_.n; ++p)
      for (const double X : axis[0]) {
        const Plate<Dim>& q = plates[p];
        const int side = X > q.x1 && X < q.x0 + l ? -1 : X < q.x0 && X > q.x1 - l ? 1 : 0;
        if (!side) continue;
        for (c[1] = 0; c[1] < m[1]; ++c[1])
          for (c[2] = 0; c[2] < m[2]; ++c[2]) {
            Vec<Dim> x;
            x[0] = X;
            for (int a = 1; a < Dim; ++a) x[a] = axis[a][c[a]];
            if (plates_.in_opening(x, p)) continue;
            x_.push_back(x);
            label_.push_back(static_cast<std::int8_t>(side * (p + 1)));
          }
      }
  }
  if (x_.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("dummy walls: too many wall particles");
}

template <int Dim>
std::vector<std::vector<std::uint32_t>> DummyWalls<Dim>::search(const Particles<Dim>& P, double reach) const {
  const std::size_t nf = P.wall_begin();
  if (nf >= std::numeric_limits<std::uint32_t>::max()) throw std::runtime_error("dummy walls: too many particles");
  // A cell grid of side `reach` over the dummy particles' box; a fluid particle outside it (it
  // has left the tank) goes to the nearest cell, which keeps the search exact (distances decide).
  Vec<Dim> lo = x_.empty() ? Vec<Dim>::Zero() : x_.front(), hi = lo;
  for (const Vec<Dim>& x : x_) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  std::array<std::int64_t, 3> nc{1, 1, 1};
  for (int a = 0; a < Dim; ++a) nc[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo[a]) / reach)) + 1;
  auto cell_of = [&](const Vec<Dim>& x, int a) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x[a] - lo[a]) / reach)), 0, nc[a] - 1);
  };
  auto flat = [&](const std::array<std::int64_t, 3>& c) { return (c[0] * nc[1] + c[1]) * nc[2] + c[2]; };
  // Counting sort of the fluid by cell, ascending index within a cell.
  const std::size_t n_cells = static_cast<std::size_t>(nc[0] * nc[1] * nc[2]);
  std::vector<std::size_t> start(n_cells + 1, 0), cell(nf);
  for (std::size_t j = 0; j < nf; ++j) {
    std::array<std::int64_t, 3> c{0, 0, 0};
    for (int a = 0; a < Dim; ++a) c[a] = cell_of(P.r[j], a);
    cell[j] = static_cast<std::size_t>(flat(c));
    ++start[cell[j] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> sorted(nf);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t j = 0; j < nf; ++j) sorted[fill[cell[j]]++] = static_cast<std::uint32_t>(j);
  }
  const double reach2 = reach * reach;
  std::vector<std::vector<std::uint32_t>> near(x_.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t w = 0; w < x_.size(); ++w) {
    std::array<std::int64_t, 3> c0{0, 0, 0}, c1{0, 0, 0}, c{0, 0, 0};
    for (int a = 0; a < Dim; ++a) {
      const std::int64_t cw = cell_of(x_[w], a);
      c0[a] = std::max<std::int64_t>(cw - 1, 0);
      c1[a] = std::min<std::int64_t>(cw + 1, nc[a] - 1);
    }
    std::vector<std::uint32_t>& out = near[w];
    for (c[0] = c0[0]; c[0] <= c1[0]; ++c[0])
      for (c[1] = c0[1]; c[1] <= c1[1]; ++c[1])
        for (c[2] = c0[2]; c[2] <= c1[2]; ++c[2]) {
          const auto f = static_cast<std::size_t>(flat(c));
          for (std::size_t s = start[f]; s < start[f + 1]; ++s)
            if ((P.r[sorted[s]] - x_[w]).squaredNorm() < reach2) out.push_back(sorted[s]);
        }
    std::sort(out.begin(), out.end()); // the fixed order of the sums
  }
  return near;
}

template <int Dim> std::size_t DummyWalls<Dim>::count_images(const Particles<Dim>& P, double reach) const {
  std::size_t n = 0;
  for (const auto& v : search(P, reach)) n += v.empty() ? 0 : 1;
  return n;
}

template <int Dim> void DummyWalls<Dim>::make_ghosts(Particles<Dim>& P, double reach) const {
  std::vector<std::vector<std::uint32_t>> near = search(P, reach);
  std::size_t count = 0;
  for (const auto& v : near) count += v.empty() ? 0 : 1;
  P.resize(P.wall_begin() + count);
  near_.resize(count);
  wall_label_.resize(count);
  std::size_t g = P.wall_begin();
  for (std::size_t w = 0; w < x_.size(); ++w) {
    if (near[w].empty()) continue;
    near_[g - P.wall_begin()] = std::move(near[w]);
    wall_label_[g - P.wall_begin()] = label_[w];
    // A dummy particle is no fluid particle's image: its id is negative (-1 - its index), its
    // key orders the wall range by index after every fluid particle, `source` is its index in
    // positions() and flip is 0 (nothing is mirrored).
    P.id[g] = -1 - static_cast<Id>(w);
    P.order[g] = image_order(w, 0);
    P.r[g] = x_[w];
    P.source[g] = w;
    P.flip[g] = 0;
    P.kind[g] = WallImage;
    ++g;
  }
  view_ = plates_.view(P.wall_begin(), wall_label_.data(), 2 * std::sqrt(l2_));
}

template <int Dim> void DummyWalls<Dim>::update_state(Particles<Dim>& P, const BodyForce<Dim>& f) const {
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) {
    const Vec<Dim>& x = P.r[g];
    double sum_W = 0, sum_pW = 0;
    Vec<Dim> sum_rho_rW = Vec<Dim>::Zero(), sum_uW = Vec<Dim>::Zero();
    for (const std::uint32_t f : near_[g - w0]) {
      const Vec<Dim> r_wf = x - P.r[f];
      const double r2 = r_wf.squaredNorm();
      if (r2 >= l2_ || !sees(P, g, f)) continue;
      const double W = kernel_.W(std::sqrt(r2));
      sum_W += W;
      sum_pW += P.p[f] * W;
      sum_rho_rW += (P.rho[f] * W) * r_wf;
      sum_uW += W * P.u[f];
    }
    double p = 0;
    Vec<Dim> u_tilde = Vec<Dim>::Zero();
    if (sum_W > 0) {
      // Adami eq. (27): p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf,
      // r_wf = r_w - r_f. The wall is at rest in the tank frame, whose acceleration is in
      // g_eff = f_NI(r_w, 0) (uniform unless the tank turns).
      p = (sum_pW + f.at(x).dot(sum_rho_rW)) / sum_W;
      // Adami eq. (22): the Shepard-interpolated fluid velocity u~ at the wall particle.
      u_tilde = sum_uW / sum_W;
    }                                                   // no fluid neighbour: p = 0, rho = rho0, u = 0
    if (std::isfinite(p_min_)) p = std::max(p, p_min_); // the same cut state equation (3)
    if (!suction_) p = std::max(p, 0.0);                // scheme.wall_suction = false: never pull
    P.p[g] = p;
    // Adami eq. (28): the wall density from the state equation, here the inverse of the linear (3).
    P.rho[g] = rho0_ + p / (c0_ * c0_);
    // The wall lattice is rigid: each dummy particle keeps the fluid lattice's cell volume.
    P.V[g] = cell_volume_;
    P.m[g] = rho0_ * cell_volume_;
    // Adami eq. (23) with the wall at rest: u_w = 2 u_wall - u~ = -u~, so that the viscous term (8)
    // sees zero velocity at the wall. Free-slip: u~ itself (no velocity jump, no friction to first
    // order; Adami instead drops the viscous wall interaction).
    P.u[g] = no_slip_ ? Vec<Dim>(-u_tilde) : u_tilde;
    // The continuity equation and the inviscid momentum terms see the wall's own velocity, zero
    // (Adami, section 2.3): impermeable, and a wall at rest does no pressure work
    // (docs/notes/blowup_investigation.md). scheme.no_slip_continuity: the viscous u (diagnostic).
    P.u_inviscid[g] = no_slip_continuity_ ? P.u[g] : Vec<Dim>::Zero();
  }
}

template <int Dim> void DummyWalls<Dim>::update_gradients(Particles<Dim>& P, const BodyForce<Dim>& f) const {
  // The wall density extrapolates the hydrostatic field (eq. 27), so its gradient is that field's,
  // grad rho_h = rho0 g_eff / c0^2, as the mirror ghosts continue it. ||D|| (for mu_T and the
  // density diffusion of the wall pairs) is the fluid's, Shepard-interpolated like u~; lambda = 1:
  // a dummy particle is no free-surface particle.
  const Vec<Dim> grad_h_uniform = rho0_ * f.g / (c0_ * c0_);
  const std::size_t w0 = P.wall_begin();
#pragma omp parallel for schedule(static)
  for (std::size_t g = w0; g < P.size(); ++g) {
    double sum_W = 0, sum_DW = 0;
    for (const std::uint32_t f : near_[g - w0]) {
      const double r2 = (P.r[g] - P.r[f]).squaredNorm();
      if (r2 >= l2_ || !sees(P, g, f)) continue;
      const double W = kernel_.W(std::sqrt(r2));
      sum_W += W;
      sum_DW += P.normD[f] * W;
    }
    P.grad_rho[g] = f.turning ? Vec<Dim>(rho0_ * f.at(P.r[g]) / (c0_ * c0_)) : grad_h_uniform;
    P.normD[g] = sum_W > 0 ? sum_DW / sum_W : 0.0;
    P.lambda[g] = 1.0;
  }
}

template <int Dim> void DummyWalls<Dim>::update_surface(Particles<Dim>& P) const {
  for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
    P.normal[g].setZero();
    P.free_surface[g] = 0;
  }
}

template <int Dim> void DummyWalls<Dim>::update_shifting(Particles<Dim>& P) const {
  for (std::size_t g = P.wall_begin(); g < P.size(); ++g) P.du[g].setZero(); // the wall does not shift
}

template <int Dim>
std::unique_ptr<WallModel<Dim>> make_dummy_walls(const Config& cfg, const TankGeometry<Dim>& geometry) {
  return std::make_unique<DummyWalls<Dim>>(cfg, geometry);
}

template class DummyWalls<2>;
template class DummyWalls<3>;
template std::unique_ptr<WallModel<2>> make_dummy_walls<2>(const Config&, const TankGeometry<2>&);
template std::unique_ptr<WallModel<3>> make_dummy_walls<3>(const Config&, const TankGeometry<3>&);

} // namespace sloshsph

#include "particles/initial_state.hpp"

#include "particles/packing.hpp"
#include "physics/terms.hpp"
#include "tank/meniscus.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sloshsph {

template <int Dim> double initial_surface(const Config& cfg, const TankGeometry<Dim>& geometry, const Vec<Dim>& x) {
  if (cfg.fill.block) return cfg.fill.block_max[Dim - 1];
  double rise = 0.0;
  if (cfg.fill.meniscus) {
    // Near an edge the higher of the two walls' profiles (docs/scheme.md, section 7.3).
    const Meniscus men{cfg.fluid.surface_tension, cfg.fluid.rho0, cfg.scheme.gravity, cfg.fill.contact_angle};
    const BoundingBox<Dim> box = geometry.bounding_box();
    for (int a = 0; a < Dim - 1; ++a) rise = std::max({rise, men.rise(x[a] - box.lo[a]), men.rise(box.hi[a] - x[a])});
  }
  return cfg.fill.height + rise;
}

template <int Dim> InitialFlowValue<Dim> initial_flow(const Config& cfg, const Vec<Dim>& x) {
  constexpr int z = z_axis<Dim>;
  const double pi = std::numbers::pi, U = cfg.initial.amplitude;
  InitialFlowValue<Dim> v{Vec<Dim>::Zero(), 0.0};
  switch (cfg.initial.flow) {
    case InitialFlow::Rest:
      break;
    case InitialFlow::TaylorGreen: {
      const double k = 2 * pi / cfg.tank.length;
      v.u[0] = U * std::sin(k * x[0]) * std::cos(k * x[z]);
      v.u[z] = -U * std::cos(k * x[0]) * std::sin(k * x[z]);
      v.p = 0.25 * cfg.fluid.rho0 * U * U * (std::cos(2 * k * x[0]) + std::cos(2 * k * x[z]));
      break;
    }
    case InitialFlow::Shear:
      v.u[0] = U * std::sin(2 * pi / cfg.tank.height * x[z]);
      break;
    case InitialFlow::StandingWave: {
      const double k = pi / cfg.tank.length, H = cfg.fill.height;
      const double omega = std::sqrt(cfg.scheme.gravity * k * std::tanh(k * H));
      const double c = U * omega / std::sinh(k * H); // a omega / sinh(kH)
      v.u[0] = -c * std::sin(k * x[0]) * std::cosh(k * x[z]);
      v.u[z] = c * std::cos(k * x[0]) * std::sinh(k * x[z]);
      break;
    }
  }
  return v;
}

template <int Dim> Lattice<Dim> fill_lattice(const Config& cfg, const TankGeometry<Dim>& geometry) {
  const double dr = cfg.dr();
  const BoundingBox<Dim> bounds = geometry.bounding_box();
  const Vec<Dim> box = bounds.hi - bounds.lo;
  Lattice<Dim> lat;
  lat.origin = bounds.lo;
  lat.cell_volume = std::pow(dr, Dim);
  for (int a = 0; a < Dim; ++a) {
    // The vertical spacing stays dr, so that N layers fill H exactly; a horizontal axis (and a
    // periodic vertical one) gets the whole number of columns nearest to L / dr, spread over L.
    const bool fit = a != z_axis<Dim> || ((geometry.periodic() >> a) & 1u);
    const double n = std::max(1.0, std::round(box[a] / dr));
    lat.count[a] = static_cast<std::int64_t>(fit ? n : std::floor(box[a] / dr + 1e-9));
    // A whole L / dr keeps dr itself, bit for bit.
    lat.spacing[a] = fit && std::abs(box[a] / dr - n) > 1e-9 ? box[a] / n : dr;
  }
  if (lat.spacing != Vec<Dim>::Constant(dr)) { // else dr^n, the earlier lattice's, bit for bit
    lat.cell_volume = 1;
    for (int a = 0; a < Dim; ++a) lat.cell_volume *= lat.spacing[a];
  }
  return lat;
}

template <int Dim> Lattice<Dim> fill_lattice(const Config& cfg) {
  return fill_lattice<Dim>(cfg, *make_tank_geometry<Dim>(cfg));
}

template <int Dim> bool fill_holds(const Config& cfg, const TankGeometry<Dim>& geometry, const Lattice<Dim>& lat,
                                   const Vec<Dim>& x, double surface) {
  // In a box every lattice point is at least half a spacing from the walls by construction; in
  // another shape (a curved wall, a baffle) the lattice is cut by the walls anywhere, and a point
  // closer than half a spacing would sit on the dummy walls' own particles: it is left out
  // (fill_clearance). Moving images have no particles of their own at the wall: there every point
  // inside is filled, so that the particles' volume is the liquid's (each point stands for its
  // cell, and the cells of the points inside tile the tank's volume, on average, at a cut wall).
  const bool clear = geometry.is_box() || cfg.wall_model == WallModelKind::Image;
  bool inside = geometry.inside(x) && (clear || geometry.signed_distance(x) <= -fill_clearance(lat));
  if (cfg.fill.block)
    for (int a = 0; a < Dim; ++a) inside = inside && x[a] > cfg.fill.block_min[a] && x[a] < cfg.fill.block_max[a];
  return inside && x[z_axis<Dim>] < surface;
}

template <int Dim> Particles<Dim> initial_state(const Config& cfg, const TankGeometry<Dim>& geometry, double a_tank0,
                                                int rank, int ranks, PackingReport* packing_report) {
  const Lattice<Dim> lat = fill_lattice<Dim>(cfg, geometry);
  const double g = cfg.scheme.gravity + a_tank0; // |g_eff| at t = 0
  const double rho0 = cfg.fluid.rho0, c0 = cfg.scheme.c0;
  // The sites of this rank's share of the fill (of the whole fill when it is packed, which moves
  // each site with its neighbours'), with their ids (the lattice order) and surface heights.
  const int packing = packing_iterations(cfg);
  std::vector<Vec<Dim>> sites;
  std::vector<double> surfaces;
  std::vector<Id> ids;
  Id next = 0; // the id of the next particle of the whole lattice
  Vec<Dim> x;
  std::int64_t k[3] = {0, 0, 0};
  for (k[0] = 0; k[0] < lat.count[0]; ++k[0])
    for (k[1] = 0; k[1] < lat.count[1]; ++k[1])
      for (k[2] = 0; k[2] < lat.count[2]; ++k[2]) {
        for (int a = 0; a < Dim; ++a) x[a] = lat.coord(k[a], a);
        const double surface = initial_surface<Dim>(cfg, geometry, x);
        if (!fill_holds<Dim>(cfg, geometry, lat, x, surface)) continue;
        const Id id = next++;
        if (packing == 0 && id % ranks != rank) continue;
        sites.push_back(x);
        surfaces.push_back(surface);
        ids.push_back(id);
      }
  double cell_volume = lat.cell_volume;
  if (packing > 0 && next > 0) {
    // Packed against the walls (particles/packing.hpp), the particles share the liquid's volume
    // equally; its surface is flat at H (no meniscus, no block: validate refuses them).
    const PackingReport rep = pack_fill<Dim>(cfg, geometry, cfg.fill.height, lat.cell_volume, packing, sites);
    if (packing_report) *packing_report = rep;
    cell_volume = geometry.volume_below(cfg.fill.height, 1.0) / static_cast<double>(next);
  }
  Particles<Dim> P;
  for (std::size_t s = 0; s < sites.size(); ++s) {
    const Id id = ids[s];
    if (id % ranks != rank) continue;
    const InitialFlowValue<Dim> flow = initial_flow<Dim>(cfg, sites[s]);
    const double p = rho0 * g * (surfaces[s] - sites[s][z_axis<Dim>]) + flow.p;
    const double rho = rho0 + p / (c0 * c0); // inverse of (3)
    P.id.push_back(id);
    P.r.push_back(sites[s]);
    P.u.push_back(flow.u);
    P.rho.push_back(rho);
    P.m.push_back(rho * cell_volume);
  }
  // Given back before P's other arrays are made (the run's peak of memory).
  std::vector<Vec<Dim>>().swap(sites);
  std::vector<double>().swap(surfaces);
  std::vector<Id>().swap(ids);
  if (next == 0) throw std::runtime_error("initial state: the fill holds no particle at this resolution");
  P.n_owned = P.id.size();
  P.resize(P.n_owned);
  P.shrink_to_fit();
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    P.p[i] = terms::pressure(P.rho[i], rho0, c0, cfg.scheme.min_pressure);
    P.V[i] = P.m[i] / P.rho[i];
    P.du[i].setZero();
  }
  return P;
}

template <int Dim> Particles<Dim> initial_state(const Config& cfg, double a_tank0) {
  return initial_state<Dim>(cfg, *make_tank_geometry<Dim>(cfg), a_tank0);
}

template double initial_surface<2>(const Config&, const TankGeometry<2>&, const Vec<2>&);
template double initial_surface<3>(const Config&, const TankGeometry<3>&, const Vec<3>&);
template InitialFlowValue<2> initial_flow<2>(const Config&, const Vec<2>&);
template InitialFlowValue<3> initial_flow<3>(const Config&, const Vec<3>&);
template Lattice<2> fill_lattice<2>(const Config&, const TankGeometry<2>&);
template Lattice<3> fill_lattice<3>(const Config&, const TankGeometry<3>&);
template Lattice<2> fill_lattice<2>(const Config&);
template Lattice<3> fill_lattice<3>(const Config&);
template bool fill_holds<2>(const Config&, const TankGeometry<2>&, const Lattice<2>&, const Vec<2>&, double);
template bool fill_holds<3>(const Config&, const TankGeometry<3>&, const Lattice<3>&, const Vec<3>&, double);
template Particles<2> initial_state<2>(const Config&, const TankGeometry<2>&, double, int, int, PackingReport*);
template Particles<3> initial_state<3>(const Config&, const TankGeometry<3>&, double, int, int, PackingReport*);
template Particles<2> initial_state<2>(const Config&, double);
template Particles<3> initial_state<3>(const Config&, double);

} // namespace sloshsph

#include "run/fill_count.hpp"

#include "boundary/dummy_walls.hpp"
#include "particles/initial_state.hpp"
#include "tank/meniscus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

namespace sloshsph {

namespace {

// The coordinate of lattice index k along an axis, computed as initial_state computes it
// (Lattice::coord with the box's origin 0).
double coord(std::int64_t k, double spacing) { return (k + 0.5) * spacing; }

// The first k in [0, n] for which pred(k) holds, pred being false then true along k.
template <class Pred> std::int64_t first_true(std::int64_t n, Pred pred) {
  std::int64_t lo = 0, hi = n;
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    if (pred(mid)) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

// Columns alike along one lateral axis: the meniscus rise above fill.height (the max with 0 that
// initial_surface takes), 2 where a wall is within reach (its ghosts double the column), and how
// many columns.
struct Run {
  double rise, w, columns;
  double layers = 0; // filled in from the vertical axis
};

std::vector<Run> lateral_runs(const Config& cfg, std::int64_t n, double s, double L, int a, double reach,
                              const std::optional<Meniscus>& men, long max_explicit, bool& exact) {
  const double lo = cfg.fill.block ? cfg.fill.block_min[a] : 0.0, hi = cfg.fill.block ? cfg.fill.block_max[a] : L;
  const std::int64_t ka = first_true(n, [&](std::int64_t k) { return coord(k, s) > lo; });
  const std::int64_t kb = std::max(ka, first_true(n, [&](std::int64_t k) { return !(coord(k, s) < hi); }));
  // The columns with a wall within reach, [ka, r0) and [r1, kb), are few (l / dr): one by one.
  // Beyond T from both walls, [p0, p1), a column has no rise (Meniscus::extent) either.
  const std::int64_t r0 = std::clamp(first_true(n, [&](std::int64_t k) { return coord(k, s) >= reach; }), ka, kb);
  const std::int64_t r1 = std::clamp(first_true(n, [&](std::int64_t k) { return L - coord(k, s) < reach; }), r0, kb);
  const double T = std::max(reach, men ? men->extent() : 0.0);
  const std::int64_t p0 = std::clamp(first_true(n, [&](std::int64_t k) { return coord(k, s) >= T; }), r0, r1);
  const std::int64_t p1 = std::clamp(first_true(n, [&](std::int64_t k) { return L - coord(k, s) < T; }), p0, r1);
  auto column = [&](std::int64_t k, double columns) {
    const double x = coord(k, s);
    const double rise = men ? std::max({0.0, men->rise(x), men->rise(L - x)}) : 0.0;
    return Run{rise, x < reach || L - x < reach ? 2.0 : 1.0, columns};
  };
  std::vector<Run> runs;
  auto band = [&](std::int64_t b, std::int64_t e, std::int64_t most) {
    const std::int64_t len = e - b, stride = len > most ? (len + most - 1) / most : 1;
    if (stride > 1) exact = false;
    for (std::int64_t k = b; k < e; k += stride) {
      const std::int64_t m = std::min(stride, e - k);
      runs.push_back(column(k + m / 2, double(m)));
    }
  };
  const std::int64_t all = std::numeric_limits<std::int64_t>::max();
  band(ka, r0, all);
  band(r0, p0, max_explicit);
  if (p1 > p0) runs.push_back(Run{0.0, 1.0, double(p1 - p0)});
  band(p1, r1, max_explicit);
  band(r1, kb, all);
  return runs;
}

// Any shape, point by point: the lattice points that fill_holds fills, and the dummy wall
// particles (DummyWalls::positions) with one of them closer than `reach`, the test of
// DummyWalls::make_ghosts with the same arithmetic. Exact; one bit per lattice point.
template <int Dim> FillCount count_points(const Config& cfg, const TankGeometry<Dim>& geometry, double reach) {
  const Lattice<Dim> lat = fill_lattice<Dim>(cfg, geometry);
  const std::int64_t n1 = lat.count[1], n2 = lat.count[2];
  auto flat = [&](const std::int64_t* k) { return static_cast<std::size_t>((k[0] * n1 + k[1]) * n2 + k[2]); };
  std::vector<bool> filled(static_cast<std::size_t>(lat.count[0] * n1 * n2));
  FillCount out;
  Vec<Dim> x;
  std::int64_t k[3] = {0, 0, 0};
  for (k[0] = 0; k[0] < lat.count[0]; ++k[0])
    for (k[1] = 0; k[1] < n1; ++k[1])
      for (k[2] = 0; k[2] < n2; ++k[2]) {
        for (int a = 0; a < Dim; ++a) x[a] = lat.coord(k[a], a);
        if (!fill_holds<Dim>(cfg, geometry, lat, x, initial_surface<Dim>(cfg, geometry, x))) continue;
        filled[flat(k)] = true;
        out.fluid += 1;
      }
  if (cfg.wall_model == WallModelKind::Image) { // ImageWalls: 2^k - 1 images of a point near k faces
    for (k[0] = 0; k[0] < lat.count[0]; ++k[0])
      for (k[1] = 0; k[1] < n1; ++k[1])
        for (k[2] = 0; k[2] < n2; ++k[2]) {
          if (!filled[flat(k)]) continue;
          for (int a = 0; a < Dim; ++a) x[a] = lat.coord(k[a], a);
          NearFaces<Dim> nf;
          geometry.faces_near(x, reach, nf);
          out.ghosts += double((std::size_t{1} << nf.count) - 1);
        }
    if (packing_iterations(cfg) > 0) { // the packing moves the sites, and some in or out of reach
      out.exact = false;
      out.about = "the images counted at the lattice sites, before the fill's packing";
    }
    return out;
  }
  const double reach2 = reach * reach;
  const DummyWalls<Dim> walls(cfg, geometry);
  for (const Vec<Dim>& w : walls.positions()) {
    // The lattice indices within reach of w along each axis, one more each side against rounding
    // (the distance decides).
    std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    bool empty = false;
    for (int a = 0; a < Dim; ++a) {
      const double s = lat.spacing[a], u = (w[a] - lat.origin[a]) / s - 0.5, r = reach / s;
      lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(u - r)) - 1);
      hi[a] = std::min<std::int64_t>(lat.count[a] - 1, static_cast<std::int64_t>(std::ceil(u + r)) + 1);
      empty = empty || lo[a] > hi[a];
    }
    bool near = false;
    for (k[0] = lo[0]; k[0] <= hi[0] && !near && !empty; ++k[0])
      for (k[1] = lo[1]; k[1] <= hi[1] && !near; ++k[1])
        for (k[2] = lo[2]; k[2] <= hi[2] && !near; ++k[2]) {
          if (!filled[flat(k)]) continue;
          for (int a = 0; a < Dim; ++a) x[a] = lat.coord(k[a], a);
          near = (x - w).squaredNorm() < reach2;
        }
    out.ghosts += near ? 1 : 0;
  }
  return out;
}

} // namespace

template <int Dim>
FillCount count_fill(const Config& cfg, const TankGeometry<Dim>& geometry, double reach, long max_explicit) {
  constexpr int z = Dim - 1;
  const BoundingBox<Dim> bounds = geometry.bounding_box();
  const bool dummy = cfg.wall_model == WallModelKind::Dummy;
  if (!geometry.is_box() || dummy) {
    // Another shape (a cylinder, baffles, a mesh) or dummy walls: point by point, up to
    // max_points lattice points (16 MiB of bits; a huge N in a box goes on to the formula).
    const Lattice<Dim> lat = fill_lattice<Dim>(cfg, geometry);
    if (double(lat.count[0]) * double(lat.count[1]) * double(lat.count[2]) <= double(max_points))
      return count_points<Dim>(cfg, geometry, reach);
    if (!geometry.is_box()) {
      // Beyond: the count of the bounding box, the liquid scaled by the ratio of the volumes
      // below the fill height, the ghosts the box's mirror ghosts.
      const BoxTank<Dim> box(bounds.hi - bounds.lo);
      Config as_box = cfg;
      as_box.wall_model = WallModelKind::Mirror;
      FillCount c = count_fill<Dim>(as_box, box, reach, max_explicit);
      const double top = cfg.fill.block ? cfg.fill.block_max[z] : cfg.fill.height;
      const double in_box = box.volume_below(top, 1.0);
      if (in_box > 0) c.fluid *= geometry.volume_below(bounds.lo[z] + top, 1.0) / in_box;
      c.exact = false;
      c.about =
          "beyond 2^27 lattice points: the fluid of the tank's bounding box scaled by the volumes, the ghosts "
          "of its mirror walls";
      return c;
    }
  }
  if (bounds.lo != Vec<Dim>::Zero())
    throw std::invalid_argument("count_fill: the fill is counted in a box tank [0, L] x [0, W] x [0, D] only");
  const Lattice<Dim> lat = fill_lattice<Dim>(cfg, geometry);
  const Vec<Dim> box = bounds.hi;
  std::optional<Meniscus> men;
  if (cfg.fill.meniscus && !cfg.fill.block)
    men = Meniscus{cfg.fluid.surface_tension, cfg.fluid.rho0, cfg.scheme.gravity, cfg.fill.contact_angle};
  FillCount out;

  // The vertical axis: a column whose surface is S holds the layers [k0, end(S)), and the layers
  // [0, zb) and [zt, nz) have a wall within reach.
  const std::int64_t nz = lat.count[z];
  const double sz = lat.spacing[z], Lz = box[z];
  const double lo_z = cfg.fill.block ? cfg.fill.block_min[z] : 0.0, hi_z = cfg.fill.block ? cfg.fill.block_max[z] : Lz;
  const std::int64_t k0 = first_true(nz, [&](std::int64_t k) { return coord(k, sz) > lo_z; });
  const std::int64_t zb = first_true(nz, [&](std::int64_t k) { return !(coord(k, sz) < reach); });
  const std::int64_t zt = std::max(zb, first_true(nz, [&](std::int64_t k) { return Lz - coord(k, sz) < reach; }));
  auto layers = [&](double rise) {
    const double S = cfg.fill.block ? cfg.fill.block_max[z] : cfg.fill.height + rise;
    const double top = std::min(hi_z, S); // x < hi_z and x < S
    const std::int64_t e = first_true(nz, [&](std::int64_t k) { return !(coord(k, sz) < top); });
    return double(std::max<std::int64_t>(0, e - k0));
  };
  auto overlap = [](double a, double b, double c, double d) { return std::max(0.0, std::min(b, d) - std::max(a, c)); };
  // Sum over the column's particles of 2^(walls within reach along z): its ghosts and itself.
  auto weighted = [&](double g) {
    return g + overlap(double(k0), k0 + g, 0.0, double(zb)) + overlap(double(k0), k0 + g, double(zt), double(nz));
  };

  std::vector<Run> xs = lateral_runs(cfg, lat.count[0], lat.spacing[0], box[0], 0, reach, men, max_explicit, out.exact);
  for (Run& r : xs) r.layers = layers(r.rise);
  double all = 0; // particles and their ghosts: sum of prod_a 2^(near_a)
  if constexpr (Dim == 2) {
    for (const Run& r : xs) {
      out.fluid += r.columns * r.layers;
      all += r.columns * r.w * weighted(r.layers);
    }
  } else {
    // Column (i, j) holds max(layers_i, layers_j) particles: fl(H + max(a, b)) is max(fl(H + a),
    // fl(H + b)) and the layer count grows with the surface. Sorted by layers, prefix sums give
    // every i its sum over j in one search.
    std::vector<Run> ys =
        lateral_runs(cfg, lat.count[1], lat.spacing[1], box[1], 1, reach, men, max_explicit, out.exact);
    for (Run& r : ys) r.layers = layers(r.rise);
    std::sort(ys.begin(), ys.end(), [](const Run& p, const Run& q) { return p.layers < q.layers; });
    const std::size_t m = ys.size();
    std::vector<double> cols(m + 1, 0), wcols(m + 1, 0), lay(m + 1, 0), wlay(m + 1, 0), key(m);
    for (std::size_t j = 0; j < m; ++j) {
      key[j] = ys[j].layers;
      cols[j + 1] = cols[j] + ys[j].columns;
      wcols[j + 1] = wcols[j] + ys[j].columns * ys[j].w;
      lay[j + 1] = lay[j] + ys[j].columns * ys[j].layers;
      wlay[j + 1] = wlay[j] + ys[j].columns * ys[j].w * weighted(ys[j].layers);
    }
    for (const Run& r : xs) {
      const std::size_t j = std::upper_bound(key.begin(), key.end(), r.layers) - key.begin(); // y columns lower
      out.fluid += r.columns * (cols[j] * r.layers + (lay[m] - lay[j]));
      all += r.columns * r.w * (wcols[j] * weighted(r.layers) + (wlay[m] - wlay[j]));
    }
  }
  out.ghosts = all - out.fluid;
  if (!out.exact) out.about = "the wall bands of the lattice were sampled";
  if (dummy) { // beyond max_points: the fluid is exact, the ghosts those of mirror walls
    out.exact = false;
    out.about = "beyond 2^27 lattice points: the ghosts of mirror walls, not of the dummy walls";
  }
  return out;
}

template <int Dim> FillCount count_fill(const Config& cfg, double reach, long max_explicit) {
  return count_fill<Dim>(cfg, *make_tank_geometry<Dim>(cfg), reach, max_explicit);
}

template FillCount count_fill<2>(const Config&, const TankGeometry<2>&, double, long);
template FillCount count_fill<3>(const Config&, const TankGeometry<3>&, double, long);
template FillCount count_fill<2>(const Config&, double, long);
template FillCount count_fill<3>(const Config&, double, long);

} // namespace sloshsph

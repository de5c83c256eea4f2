#include "run/fill_count.hpp"

#include "particles/initial_state.hpp"
#include "tank/meniscus.hpp"

#include <algorithm>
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

} // namespace

template <int Dim>
FillCount count_fill(const Config& cfg, const TankGeometry<Dim>& geometry, double reach, long max_explicit) {
  constexpr int z = Dim - 1;
  const BoundingBox<Dim> bounds = geometry.bounding_box();
  if (!geometry.is_box()) {
    // Another shape (a cylinder, baffles): the count of its bounding box, the liquid scaled by the
    // ratio of the volumes below the fill height; approximate (the wall particles of DummyWalls
    // are not counted either: the ghosts are the box's mirror ghosts).
    const BoxTank<Dim> box(bounds.hi - bounds.lo);
    FillCount c = count_fill<Dim>(cfg, box, reach, max_explicit);
    const double top = cfg.fill.block ? cfg.fill.block_max[z] : cfg.fill.height;
    const double in_box = box.volume_below(top, 1.0);
    if (in_box > 0) c.fluid *= geometry.volume_below(bounds.lo[z] + top, 1.0) / in_box;
    c.exact = false;
    return c;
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

#include "particles/packing.hpp"

#include "boundary/walls.hpp"
#include "kernel/wendland.hpp"
#include "neighbours/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sloshsph {

template <int Dim> PackingReport pack_fill(const Config& cfg, const TankGeometry<Dim>& geometry, double surface,
                                           double cell_volume, int iterations, std::vector<Vec<Dim>>& r) {
  constexpr int z = z_axis<Dim>;
  PackingReport rep;
  const std::size_t n = r.size();
  if (iterations <= 0 || n == 0) return rep;
  const double dr = cfg.dr(), l = cfg.l();
  // l^2 / 8 = h^2 / 2, Lind et al.'s coefficient (h = l / 2); the cap keeps a particle from
  // jumping a neighbour while the first steps are large.
  const double coefficient = l * l / 8, cap = 0.05 * dr;
  const WendlandC2<Dim> kernel(l);
  const double steepest = l / 4; // where |dW/dr| is largest (q = 1/2)
  const auto walls = make_wall_model<Dim>(cfg, geometry);

  // The packing's own particles: the fill at rest with the lattice cell's volume; the wall model
  // gives its images their positions and volumes (the Jacobian at a curved face).
  Particles<Dim> Q;
  Q.resize(n);
  Q.n_owned = n;
  std::iota(Q.id.begin(), Q.id.end(), Id{0});
  for (std::size_t i = 0; i < n; ++i) {
    Q.r[i] = r[i];
    Q.u[i].setZero();
    Q.du[i].setZero();
    Q.rho[i] = cfg.fluid.rho0;
    Q.m[i] = cfg.fluid.rho0 * cell_volume;
    Q.V[i] = cell_volume;
    Q.p[i] = 0;
    Q.free_surface[i] = 0;
  }
  const BodyForce<Dim> no_force(Vec<Dim>::Zero());
  NeighbourList<Dim> list;
  std::vector<Vec<Dim>> pos, step(n);
  std::vector<double> vol;
  for (int it = 0; it < iterations; ++it) {
    Q.resize(n);
    walls->make_ghosts(Q, l);
    walls->update_state(Q, no_force);
    pos.assign(Q.r.begin(), Q.r.end());
    vol.assign(Q.V.begin(), Q.V.end());
    // The free surface's mirror: the liquid above H is the liquid below it, reflected, and so are
    // the wall's images below H (the corner images where the surface meets the wall).
    for (std::size_t i = 0; i < Q.size(); ++i)
      if (Q.r[i][z] < surface && surface - Q.r[i][z] < l) {
        Vec<Dim> x = Q.r[i];
        x[z] = 2 * surface - x[z];
        pos.push_back(x);
        vol.push_back(Q.V[i]);
      }
    list.build(pos, n, l);
    double largest = 0;
#pragma omp parallel for schedule(static) reduction(max : largest)
    for (std::size_t i = 0; i < n; ++i) {
      Vec<Dim> sum = Vec<Dim>::Zero();
      NeighbourRow row = list.row(i);
      for (unsigned j; row.next(j);) {
        const Vec<Dim> x_ji = pos[j] - pos[i];
        const double d = x_ji.norm();
        // The kernel's slope taken no lower than its steepest, at l / 4, inside that distance: the
        // Wendland gradient vanishes as two particles meet, and a particle pushed towards the wall
        // would otherwise stop feeling its own image.
        if (!(d < l && d > 0)) continue;
        sum += (-kernel.dWdr(std::max(d, steepest)) / d) * vol[j] * x_ji;
      }
      Vec<Dim> s = -coefficient * sum;
      const double size = s.norm();
      if (size > cap) s *= cap / size;
      step[i] = s;
      largest = std::max(largest, std::min(size, cap));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec<Dim> x = Q.r[i] + step[i];
      if (geometry.inside(x) && x[z] < surface) Q.r[i] = x;
    }
    if (it == 0) rep.first_step = largest / dr;
    rep.last_step = largest / dr;
    rep.iterations = it + 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    rep.moved = std::max(rep.moved, (Q.r[i] - r[i]).norm() / dr);
    r[i] = Q.r[i];
  }
  return rep;
}

template PackingReport pack_fill<2>(const Config&, const TankGeometry<2>&, double, double, int, std::vector<Vec<2>>&);
template PackingReport pack_fill<3>(const Config&, const TankGeometry<3>&, double, double, int, std::vector<Vec<3>>&);

} // namespace sloshsph

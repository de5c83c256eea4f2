// make_tank_geometry: the tank of a case, from [tank] (tank.shape, [[tank.baffles]], tank.mesh).
#include "boundary/baffled_tank.hpp"
#include "boundary/cylinder_tank.hpp"
#include "boundary/geometry.hpp"
#include "boundary/mesh_tank.hpp"
#include "boundary/stl_mesh.hpp"

#include <fmt/format.h>

namespace sloshsph {

template <int Dim> std::unique_ptr<TankGeometry<Dim>> make_tank_geometry(const Config& cfg) {
  const Vec<Dim> box = tank_box<Dim>(cfg);
  if (cfg.tank.shape == TankShape::Cylinder && cfg.tank.baffles.empty()) // the case's rules: L = D
    return std::make_unique<CylinderTank<Dim>>(0.5 * cfg.tank.length, cfg.tank.width);
  if (cfg.tank.shape == TankShape::Mesh) {
    if constexpr (Dim == 3) { // the case's rules: 3D, no baffles
      TriangleMesh mesh = read_stl(cfg.tank.mesh_file);
      // [tank] gives the box the mesh lies in: the lattice, the wall bands and the energy scale
      // are laid out in it.
      Vec<3> lo, hi;
      mesh.bounds(lo, hi);
      const double tol = 1e-9 * box.maxCoeff();
      for (int a = 0; a < 3; ++a)
        if (lo[a] < -tol || hi[a] > box[a] + tol)
          throw MeshError(
              fmt::format("'{}': the mesh spans [{:.6g}, {:.6g}] m along {}, outside [0, {:.6g}] m of "
                          "[tank] (tank.length, tank.width, tank.height give the box the mesh lies in)",
                          cfg.tank.mesh_file, lo[a], hi[a], "xyz"[a], box[a]));
      return std::make_unique<MeshTank>(std::move(mesh));
    } else {
      throw std::invalid_argument("tank.shape = \"mesh\" is 3D only");
    }
  }
  if (cfg.tank.baffles.empty()) return std::make_unique<BoxTank<Dim>>(box, cfg.periodic);
  // Plates across the box or the cylinder.
  std::vector<Plate<Dim>> plates;
  for (const BaffleConfig& b : cfg.tank.baffles) {
    Plate<Dim> p;
    p.x0 = b.x - 0.5 * b.thickness;
    p.x1 = b.x + 0.5 * b.thickness;
    p.open = b.hole_z.size() == 2;
    if (p.open) {
      p.lo[z_axis<Dim>] = b.hole_z[0];
      p.hi[z_axis<Dim>] = b.hole_z[1];
      if constexpr (Dim == 3) { // without hole_y: the whole width
        p.lo[1] = b.hole_y.size() == 2 ? b.hole_y[0] : 0.0;
        p.hi[1] = b.hole_y.size() == 2 ? b.hole_y[1] : box[1];
      }
    }
    plates.push_back(p);
  }
  if (cfg.tank.shape == TankShape::Cylinder)
    return std::make_unique<BaffledTank<Dim>>(
        std::make_unique<CylinderTank<Dim>>(0.5 * cfg.tank.length, cfg.tank.width), std::move(plates));
  return std::make_unique<BaffledTank<Dim>>(box, std::move(plates));
}

template std::unique_ptr<TankGeometry<2>> make_tank_geometry<2>(const Config&);
template std::unique_ptr<TankGeometry<3>> make_tank_geometry<3>(const Config&);

} // namespace sloshsph

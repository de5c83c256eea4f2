// Tanks that are not a box (issue 55), at rest under gravity with dummy walls: the horizontal
// cylinder (tank.shape = "cylinder"), the box with a baffle ([[tank.baffles]]) pierced below
// the fill line, and a tank read from an STL mesh (tank.shape = "mesh"). The checks of test_hydrostatic.cpp (support/checks.hpp): the bottom pressure
// within 1% of rho0 g H, H the depth at the lowest point, the kinetic energy below
// 1e-5 rho0 g H^2 L and not growing, the volume error below 0.1%. docs/notes/tank_shapes.md
// has the numbers they print.
#include "boundary/baffled_tank.hpp"
#include "boundary/stl_mesh.hpp"
#include "boundary/walls.hpp"
#include "particles/initial_state.hpp"
#include "scheme/delta_les_sph.hpp"
#include "support/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sloshsph;

namespace {

// A cylinder's bottom is its lowest line, z = 0 at x = R: the mean of p + rho0 |g_eff| z over
// the particles below z = 3 dr (its two lowest rows of liquid, over the middle third of the
// chord; in hydrostatics p + rho0 g z = rho0 g H everywhere). The same for any tank whose lowest
// points are at z = 0 (the mesh tank's flat bottom between its chamfers).
template <int Dim> double cylinder_bottom_pressure(const Simulation<Dim>& sim, double g_eff) {
  const Config& cfg = sim.config();
  const auto& P = sim.particles();
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const double z = P.r[i][z_axis<Dim>];
    if (z >= 3 * cfg.dr()) continue;
    if constexpr (Dim == 3) { // away from the end walls, as bottom_pressure is from the box's
      if (P.r[i][1] < cfg.l() || P.r[i][1] > cfg.tank.width - cfg.l()) continue;
    }
    sum += P.p[i] + cfg.fluid.rho0 * g_eff * z;
    ++n;
  }
  return n > 0 ? sum / n : NAN;
}

// Every particle is still in the liquid's domain (none in the plate, none through it).
template <int Dim> void expect_all_inside(const Config& cfg) {
  Simulation<Dim> sim(cfg);
  const auto geometry = make_tank_geometry<Dim>(cfg);
  std::size_t left0 = 0;
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i) left0 += sim.particles().r[i][0] < 0.05;
  sim.run(nullptr);
  const auto& P = sim.particles();
  std::size_t left = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_TRUE(geometry->inside(P.r[i])) << P.r[i].transpose();
    left += P.r[i][0] < 0.05;
  }
  std::printf("left of the baffle: %zu particles at t = 0, %zu at the end\n", left0, left);
}

// One evaluation of the scheme on the fill of cfg, with the liquid beyond x = 0.05 m (the plate's
// mid-plane) disturbed or not: how many particles before the plate got other rates.
std::size_t rates_changed_before_the_plate(const Config& cfg) {
  const auto geometry = make_tank_geometry<2>(cfg);
  const auto walls = make_wall_model<2>(cfg, *geometry);
  Particles<2> P = initial_state<2>(cfg, *geometry, 0.0);
  Particles<2> Q = P;
  for (std::size_t i = 0; i < Q.n_owned; ++i)
    if (Q.r[i][0] > 0.05) {
      Q.rho[i] *= 1.001;
      Q.u[i] = Vec<2>(0.02, -0.01);
    }
  DeltaLesSph<2> a(cfg), b(cfg);
  const Vec<2> g = a.g_eff(Vec<2>::Zero());
  Rates<2> ra, rb;
  StageReport ea, eb;
  a.evaluate(P, *walls, BodyForce<2>(g), ra, ea);
  b.evaluate(Q, *walls, BodyForce<2>(g), rb, eb);
  std::size_t changed = 0, before = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.r[i][0] >= 0.0475) continue; // the plate's low face
    ++before;
    changed += ra.du[i] != rb.du[i] || ra.drho[i] != rb.drho[i] || ra.dr[i] != rb.dr[i];
  }
  EXPECT_GT(before, 200u);
  return changed;
}

} // namespace

// The plate of baffle_2d, 2 dr thick against l = 4 dr, closed: the liquid on one side does not
// act on the other through it (neighbours/plate_view.hpp). The rates of every particle before it
// are the same bits whatever the liquid beyond it does; through baffle_2d's opening some feel it.
// Without the plates' test (every pair within l seen), 91 of the particles before it did.
TEST(TankShapes, NothingActsThroughAClosedPlate) {
  const Config closed =
      test_support::test_case("cases/test/baffle_2d.toml", {"tank.baffles=[{x = 0.05, thickness = 0.005}]"});
  EXPECT_EQ(rates_changed_before_the_plate(closed), 0u);
  const std::size_t through = rates_changed_before_the_plate(test_support::test_case("cases/test/baffle_2d.toml"));
  EXPECT_GT(through, 0u);
  std::printf("particles before the plate whose rates change with the liquid beyond it: closed 0, open %zu\n", through);
}

// The same plate closed, to 0.6 s: two compartments at rest. When the plate's wall particles were
// filled from both sides at once, both compartments' first modes grew from 0.35 s on (E_K 1.1e-5
// J/m at 0.5 s, 1.4 times the limit); each side now has its own.
TEST(TankShapes, HydrostaticClosedBaffle2D) {
  const Config cfg = test_support::test_case("cases/test/baffle_2d.toml",
                                             {"tank.baffles=[{x = 0.05, thickness = 0.005}]", "end_time=0.6"});
  test_support::expect_still_liquid<2>(cfg, 0.0);
}

// The disc of diameter 0.06 m, half full, N = 12 (204 particles).
TEST(TankShapes, HydrostaticCylinder2D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml");
  ASSERT_EQ(cfg.tank.shape, TankShape::Cylinder);
  test_support::expect_still_liquid<2>(cfg, 0.0, cylinder_bottom_pressure<2>);
}

// The same disc with moving images (walls.model = "image"), the fill packed against the curved
// wall (fill.packing, its default with images; unpacked, the bottom pressure is 2.6% off and E_K
// reaches 14 times the limit: docs/notes/wall_models.md). To 0.6 s, twice the case's end: E_K
// peaks at 0.2 s (5.3e-7 J/m, a ninth of the limit) and then decays (2.8e-8 by 0.9 s), so over
// 0.3 s its largest value falls in the second half.
TEST(TankShapes, HydrostaticCylinderImages2D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\"", "end_time=0.6"});
  ASSERT_EQ(packing_iterations(cfg), kDefaultPackingIterations);
  test_support::expect_still_liquid<2>(cfg, 0.0, cylinder_bottom_pressure<2>);
}

// The cylinder of HydrostaticCylinder3D with moving images, packed: without the images' rule on
// du at the curved wall (ImageWalls::constrain_shifting) a slow flow grew (docs/notes/wall_models.md).
// To 0.4 s: E_K stays near 4e-8 J to 0.15 s (a third of the limit, its largest value there in the
// second half by 5%) and decays after (2.5e-8 by 0.37 s).
TEST(TankShapes, HydrostaticCylinderImages3D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_3d.toml",
                                             {"scheme.kernel_radius=3.0", "walls.model=\"image\"", "end_time=0.4"});
  test_support::expect_still_liquid<3>(cfg, 0.0, cylinder_bottom_pressure<3>);
}

// The box of hydrostatic_2d.toml with a plate 2 dr thick across its middle, open below 1 cm.
TEST(TankShapes, HydrostaticBaffle2D) {
  const Config cfg = test_support::test_case("cases/test/baffle_2d.toml");
  ASSERT_EQ(cfg.tank.baffles.size(), 1u);
  test_support::expect_still_liquid<2>(cfg, 0.0);
  expect_all_inside<2>(test_support::test_case("cases/test/baffle_2d.toml", {"end_time=0.1"}));
}

// The same with a plate whose faces are off the lattice (thickness 1.72 dr, 0.7 mm off centre):
// the fill leaves a band of less than half a spacing on each side, which DummyWalls fills.
TEST(TankShapes, HydrostaticBaffleOffLattice2D) {
  const Config cfg = test_support::test_case("cases/test/baffle_2d.toml",
                                             {"tank.baffles=[{x = 0.0507, thickness = 0.0043, hole_z = [0.0, 0.01]}]"});
  test_support::expect_still_liquid<2>(cfg, 0.0);
}

// The disc with a rib: a plate 2 dr thick at a third of the diameter, open below 8 mm (3.2 dr), as
// a fuel tank's rib with its drain hole; every particle stays in the liquid's domain. (Across the
// lowest line instead, the bottom rows the pressure is measured on are the few particles in the
// drain hole: 1.9%, and E_K does not settle within 0.3 s; docs/notes/tank_shapes.md.)
TEST(TankShapes, HydrostaticCylinderWithABaffle2D) {
  const std::string rib = "tank.baffles=[{x = 0.02, thickness = 0.005, hole_z = [0.0, 0.008]}]";
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {rib});
  ASSERT_EQ(cfg.tank.shape, TankShape::Cylinder);
  ASSERT_EQ(cfg.tank.baffles.size(), 1u);
  test_support::expect_still_liquid<2>(cfg, 0.0, cylinder_bottom_pressure<2>);
  expect_all_inside<2>(test_support::test_case("cases/test/cylinder_2d.toml", {rib, "end_time=0.1"}));
}

// The cylinder 0.03 m long (flat end walls), N = 10 (1380 particles), l = 3 dr as in
// Hydrostatic.Tank3D (at 2.7 dr the lattice biases the pressure by 1.6%).
TEST(TankShapes, HydrostaticCylinder3D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_3d.toml", {"scheme.kernel_radius=3.0"});
  test_support::expect_still_liquid<3>(cfg, 0.0, cylinder_bottom_pressure<3>);
}

// The same cylinder with a rib (a plate 0.0065 m thick at x = D / 3, open below 8 mm across the
// whole width): the first run of a baffle in 3D.
TEST(TankShapes, HydrostaticCylinderWithABaffle3D) {
  const std::string rib = "tank.baffles=[{x = 0.02, thickness = 0.0065, hole_z = [0.0, 0.008]}]";
  const Config cfg = test_support::test_case("cases/test/cylinder_3d.toml", {"scheme.kernel_radius=3.0", rib});
  ASSERT_EQ(cfg.tank.baffles.size(), 1u);
  test_support::expect_still_liquid<3>(cfg, 0.0, cylinder_bottom_pressure<3>);
}

// The prism of chamfered_tank.stl (its lower edges cut at 45 degrees), N = 10, l = 3 dr as the
// cylinder's; every particle stays inside the mesh.
TEST(TankShapes, HydrostaticMeshTank3D) {
  const Config cfg = test_support::test_case("cases/test/mesh_tank_3d.toml", {"scheme.kernel_radius=3.0"});
  ASSERT_EQ(cfg.tank.shape, TankShape::Mesh);
  test_support::expect_still_liquid<3>(cfg, 0.0, cylinder_bottom_pressure<3>);
  Simulation<3> sim(cfg);
  const auto geometry = make_tank_geometry<3>(cfg);
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i) EXPECT_TRUE(geometry->inside(sim.particles().r[i]));
}

// A mesh that does not lie within the box of [tank] is refused, naming the file and the axis.
TEST(TankShapes, AMeshOutsideItsBoxIsRefused) {
  const Config cfg = test_support::test_case("cases/test/mesh_tank_3d.toml", {"tank.length=0.05"});
  try {
    make_tank_geometry<3>(cfg);
    FAIL() << "a mesh outside its box was accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("chamfered_tank.stl': the mesh spans [0, 0.06] m along x, outside [0, 0.05]"),
              std::string::npos)
        << e.what();
  }
}

namespace {

// sum m u_x over the particles with x < x_cut (or x >= x_cut) at every observation, its times,
// and (when asked) the walls' pressure work at the end.
void compartment_momentum(const Config& cfg, double x_cut, bool below, std::vector<double>& t, std::vector<double>& p,
                          double* W_wall = nullptr) {
  Simulation<2> sim(cfg);
  sim.run([&](const Observation<2>& o) {
    double sum = 0;
    for (std::size_t i = 0; i < o.particles.n_owned; ++i)
      if ((o.particles.r[i][0] < x_cut) == below) sum += o.particles.m[i] * o.particles.u[i][0];
    t.push_back(o.t);
    p.push_back(sum);
  });
  if (W_wall) *W_wall = sim.budget_row().W_wall_pressure;
}

// The free period of that momentum after t_free.
double compartment_period(const Config& cfg, double x_cut, bool below, double t_free) {
  std::vector<double> t, p;
  compartment_momentum(cfg, x_cut, below, t, p);
  return test_support::free_period(t, p, t_free);
}

} // namespace

// A closed plate makes two tanks: the sway tank of LateralMotion (L = H = 1 m, g = 1, free slip,
// dummy walls, N = 20) with a plate 2 dr thick at x = 0.5 m, swayed for three cycles at 0.41 Hz
// (near the first mode of a compartment 0.45 m long) and then free: each compartment sloshes at the
// period of the box 0.45 m long alone, to 1e-4 (measured: the same 2.7759 s; the left
// compartment's sum m u_x follows the box's within 7e-6 of its largest value; with the plates
// transparent, before 2026-12-25, the same run did not settle into any mode: 76 zero crossings).
TEST(TankShapes, AClosedPlateMakesTwoTanks) {
  const std::vector<std::string> common = {"walls.model=\"dummy\"", "resolution.N=20", "motion_x.frequency=0.41205",
                                           "end_time=14.6"};
  const double t_free = 3 / 0.41205;
  std::vector<std::string> plate = common, box = common;
  plate.push_back("tank.baffles=[{x = 0.5, thickness = 0.1}]");
  box.push_back("tank.length=0.45");
  const double T_box = compartment_period(test_support::test_case("cases/test/sway_2d.toml", box), 1.0, true, t_free);
  const Config with_plate = test_support::test_case("cases/test/sway_2d.toml", plate);
  const double T_left = compartment_period(with_plate, 0.5, true, t_free);
  const double T_right = compartment_period(with_plate, 0.5, false, t_free);
  std::printf("free period: box 0.45 m %.5f s, compartments %.5f s and %.5f s\n", T_box, T_left, T_right);
  ASSERT_TRUE(std::isfinite(T_box));
  EXPECT_NEAR(T_left / T_box, 1.0, 1e-4);
  EXPECT_NEAR(T_right / T_box, 1.0, 1e-4);
}

// Moving images with closed plates (walls.model = "image"): each compartment is the box it bounds,
// with the box's mirror ghosts. The sway tank of AClosedPlateMakesTwoTanks, its plate at
// 0.45 <= x <= 0.55 m, through the three forced cycles and the first free one: the left
// compartment's sum m u_x is that of the box 0.45 m long with mirror ghosts, observation by
// observation, bit for bit (the same pairs summed in the same order), and the walls' pressure
// work is twice the box's (the right compartment is the same box 0.55 m further: measured within
// 1.6e-6 of it, the round-off of its other coordinates grown over the run).
TEST(TankShapes, ClosedPlatesWithImagesAreMirrorBoxes) {
  // A fixed step (below the bounds of eq. 10 and the diffusion's), so that both runs observe the
  // same times: the bounds are maxima over the liquid, which the right compartment joins.
  const std::vector<std::string> common = {"resolution.N=20", "motion_x.frequency=0.41205", "end_time=9.7",
                                           "scheme.dt_max=0.003"};
  std::vector<std::string> plate = common, box = common;
  plate.push_back("tank.baffles=[{x = 0.5, thickness = 0.1}]");
  plate.push_back("walls.model=\"image\"");
  box.push_back("tank.length=0.45");
  std::vector<double> t_box, p_box, t_plate, p_plate;
  double W_box = 0, W_plate = 0;
  compartment_momentum(test_support::test_case("cases/test/sway_2d.toml", box), 1.0, true, t_box, p_box, &W_box);
  compartment_momentum(test_support::test_case("cases/test/sway_2d.toml", plate), 0.5, true, t_plate, p_plate,
                       &W_plate);
  ASSERT_EQ(t_box.size(), t_plate.size());
  double largest = 0, worst = 0, worst_t = 0;
  for (std::size_t k = 0; k < t_box.size(); ++k) {
    ASSERT_EQ(t_plate[k], t_box[k]) << "observation " << k;
    largest = std::max(largest, std::abs(p_box[k]));
    if (std::abs(p_plate[k] - p_box[k]) > worst) worst = std::abs(p_plate[k] - p_box[k]), worst_t = t_box[k];
  }
  std::printf(
      "left compartment against the box: largest |sum m u_x| %.4g, largest difference %.3g (at %.2f s); "
      "W_wall_pressure box %.3g, plated tank %.3g J/m\n",
      largest, worst, worst_t, W_box, W_plate);
  EXPECT_GT(largest, 0.1);
  EXPECT_EQ(worst, 0.0);
  EXPECT_NEAR(W_plate, 2 * W_box, 1e-5 * std::abs(W_box)); // two compartments, each the box
}

#pragma once
// Energy budget and tank loads (paper section V, eqs. 11-19; docs/scheme.md, section 6), built from
// the state, the first-stage report and the RK4-integrated powers. No neighbour loop here.
#include "boundary/geometry.hpp"
#include "core/config.hpp"
#include "diagnostics/powers.hpp"
#include "parallel/exact_sum.hpp"
#include "particles/particles.hpp"
#include "physics/terms.hpp"
#include "scheme/delta_les_sph.hpp"
#include "scheme/halo_sync.hpp"
#include "tank/frame.hpp"
#include "tank/motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sloshsph {

struct BudgetRow {
  double E_K = 0, E_P = 0, E_C = 0, E_total = 0; // J (per m of width in 2D), tank frame, eq. (12)
  double volume = 0, volume_error = 0;           // m^3 (m^2 in 2D); relative to t = 0
  double max_speed = 0, max_p = 0, min_p = 0;    // m/s, Pa
  // Dissipated energies, positive, E_D = -integral P dt (eq. 15), J.
  double E_D_viscous = 0, E_D_turbulent = 0, E_D_diffusion = 0, E_D_shifting = 0, E_D_total = 0;
  double W_wall_pressure = 0; // J, integral of P_wall_pressure
  double W_non_inertial = 0;  // J, integral of P_NI
  double E_wall_clip = 0;     // J, energy change of particles put back inside the tank
  double closure = 0;         // J, (E - E(0)) - integral of all powers
  double closure_rel = 0;     // closure / dE
  double F_z = 0, F_z_momentum = 0, F_z_dyn = 0, F_z_no_weight = 0; // N, eq. (17)
  double F_x = 0, F_y = 0, F_x_momentum = 0, F_y_momentum = 0;      // N, the horizontal loads
  double M_x = 0, M_y = 0, M_z = 0; // N m, the liquid's moment on a turning tank about the pivot, tank axes
  double M_x_momentum = 0, M_y_momentum = 0, M_z_momentum = 0; // N m, the same from the angular-momentum balance
  double W_gravity_turn = 0;                                   // J, integral of P_gravity_turn
  double W_ext = 0, W_ext_dyn = 0, E_M_stat = 0;               // J, eqs. (16), (18)
  double wc_ratio = 0;                                         // c0 / max(U, sqrt(dp/rho0)): eq. (4) wants >= 10
  // The spring-mounted tank (zero for a prescribed motion), J: the structure's kinetic energy, the
  // spring's (with gravity, about the equilibrium), the liquid's kinetic energy of the frame motion
  // 1/2 sum m (|u + v e_z|^2 - |u|^2), the structural dissipation (positive), the system's energy
  // and its closure residual (docs/outputs.md).
  double E_K_tank = 0, E_spring = 0, E_K_frame = 0;
  double E_D_struct_viscous = 0, E_D_struct_coulomb = 0, E_D_struct = 0;
  double E_system = 0, closure_system = 0, closure_system_rel = 0;
};

// The energies of a spring-mounted tank (tank/spring_mass.hpp) at one instant, J.
struct TankEnergy {
  double E_K_tank = 0, E_spring = 0;
};

template <int Dim> class EnergyBudget {
 public:
  EnergyBudget() = default;
  EnergyBudget(const Config& cfg, const TankGeometry<Dim>& geometry, double stroke)
      : rho0_(cfg.fluid.rho0), c0_(cfg.scheme.c0), p_min_(cfg.scheme.min_pressure), g_(cfg.scheme.gravity),
        turning_(cfg.motion.rotates()) {
    // dE = rho0 g L W H 2A (paper, section VI), L W H the tank's volume below the fill height; with
    // no stroke, 2A is replaced by H.
    dE_ = geometry.volume_below(cfg.fill.height, rho0_ * g_) * (stroke > 0 ? stroke : cfg.fill.height);
  }

  // The sums over the particles of other ranks (a run split over MPI ranks); none by default.
  void set_halo_sync(const HaloSync<Dim>* sync) { sync_ = sync; }

  // Call once with the state at t = 0 (the tank at rest), and the tank's energies when it is on
  // springs; `state0`: the tank's state at t = 0 (its orientation sets E_P for a tank that turns).
  void start(const Particles<Dim>& P, const TankEnergy* tank = nullptr, const TankState& state0 = TankState()) {
    integrals_.fill(0.0);
    const BudgetRow r = measure(P, state0);
    E0_ = r.E_total;
    V0_ = r.volume;
    ExactSum M;
    for (std::size_t i = 0; i < P.n_owned; ++i) M.add(P.m[i]);
    sync().sum(&M, 1);
    M_ = M.value();
    E_tank0_ = tank ? tank->E_K_tank + tank->E_spring : 0.0;
  }

  PowerArray& integrals() { return integrals_; }
  const PowerArray& integrals() const { return integrals_; }
  double dE() const { return dE_; }
  double mass() const { return M_; }
  double E0() const { return E0_; }
  double E_tank0() const { return E_tank0_; }
  void restore(double E0, double V0, double M, double E_tank0, const PowerArray& integrals) {
    E0_ = E0;
    V0_ = V0;
    M_ = M;
    E_tank0_ = E_tank0;
    integrals_ = integrals;
  }
  double V0() const { return V0_; }

  // `structure`: the energies of a spring-mounted tank, null for a prescribed motion.
  BudgetRow row(const Particles<Dim>& P, const StageReport& rep, const TankState& tank,
                const TankEnergy* structure = nullptr) const {
    BudgetRow r = measure(P, tank);
    r.volume_error = V0_ > 0 ? r.volume / V0_ - 1.0 : 0.0;
    const PowerArray& I = integrals_;
    r.E_D_viscous = -I[P_viscous];
    r.E_D_turbulent = -I[P_turbulent];
    r.E_D_diffusion = -I[P_diffusion];
    r.E_D_shifting = -I[P_shifting];
    r.E_D_total = r.E_D_viscous + r.E_D_turbulent + r.E_D_diffusion + r.E_D_shifting;
    r.W_wall_pressure = I[P_wall_pressure];
    r.W_non_inertial = I[P_non_inertial];
    r.E_wall_clip = I[P_wall_clip];
    double integrated = 0;
    for (std::size_t k = 0; k < n_powers; ++k)
      if (in_closure(k)) integrated += I[k];
    r.closure = (r.E_total - E0_) - integrated;
    r.closure_rel = r.closure / dE_;
    r.F_z = rep.Fz_pairs;
    r.F_z_momentum = rep.Fz_momentum;
    r.F_z_dyn = rep.Fz_pairs + M_ * (g_ + tank.a); // (17)
    r.F_z_no_weight = rep.Fz_pairs + M_ * g_;
    r.W_ext = -I[P_load_work];         // (16)
    r.W_ext_dyn = -I[P_load_work_dyn]; // (18)
    r.M_x = rep.moment[0];
    r.M_y = rep.moment[1];
    r.M_z = rep.moment[2];
    r.M_x_momentum = rep.moment_balance[0];
    r.M_y_momentum = rep.moment_balance[1];
    r.M_z_momentum = rep.moment_balance[2];
    r.W_gravity_turn = I[P_gravity_turn];
    r.F_x = rep.Fxy_pairs[0];
    r.F_y = rep.Fxy_pairs[1];
    r.F_x_momentum = rep.Fxy_momentum[0];
    r.F_y_momentum = rep.Fxy_momentum[1];
    r.E_M_stat = M_ * (0.5 * tank.v * tank.v + g_ * tank.z);
    for (const TankState::Axis& h : tank.lateral) r.E_M_stat += M_ * 0.5 * h.v * h.v;
    const double dp = std::max(r.max_p - r.min_p, 0.0);
    const double scale = std::max(r.max_speed, std::sqrt(dp / rho0_));
    r.wc_ratio = scale > 0 ? c0_ / scale : INFINITY;
    if (structure) {
      // Tank + spring + liquid in the inertial frame (docs/motion_laws.md, eq. S2): E_total plus
      // the frame's share of the liquid's kinetic energy, v sum m w + M v^2 / 2, plus the tank's.
      constexpr int z = z_axis<Dim>;
      ExactSum m_w;
      for (std::size_t i = 0; i < P.n_owned; ++i) m_w.add(P.m[i] * P.u[i][z]);
      sync().sum(&m_w, 1);
      const double sum_m_w = m_w.value();
      r.E_K_tank = structure->E_K_tank;
      r.E_spring = structure->E_spring;
      r.E_K_frame = tank.v * sum_m_w + 0.5 * M_ * tank.v * tank.v;
      r.E_D_struct_viscous = 0.0 - I[P_struct_viscous]; // 0 - x: no "-0" in the outputs
      r.E_D_struct_coulomb = 0.0 - I[P_struct_coulomb];
      r.E_D_struct = r.E_D_struct_viscous + r.E_D_struct_coulomb;
      r.E_system = r.E_total + r.E_K_frame + r.E_K_tank + r.E_spring;
      double sys = 0;
      for (std::size_t k = 0; k < n_powers; ++k)
        if (in_system_closure(k)) sys += I[k];
      r.closure_system = (r.E_system - E0_ - E_tank0_) - sys;
      r.closure_system_rel = r.closure_system / dE_;
    }
    return r;
  }

 private:
  // The sums over particles are exact (parallel/exact_sum.hpp): their bits do not depend on the
  // order of the particles, nor, with MPI, on how they are split among ranks.
  // E_P = sum m g z, or -sum m g_t . r in the axes of a tank that turns (tank/frame.hpp).
  BudgetRow measure(const Particles<Dim>& P, const TankState& tank) const {
    BudgetRow r;
    r.max_p = -INFINITY;
    r.min_p = INFINITY;
    constexpr int z = z_axis<Dim>;
    const Vec<Dim> g_t = turning_ ? from_3d<Dim>(frame_kinematics(tank, g_).g_t) : Vec<Dim>();
    ExactSum E_K, E_P, E_C, volume;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      const double m = P.m[i], rho = P.rho[i];
      E_K.add(0.5 * m * P.u[i].squaredNorm());
      E_P.add(turning_ ? -m * g_t.dot(P.r[i]) : m * g_ * P.r[i][z]);
      E_C.add(m * terms::elastic_energy(rho, rho0_, c0_, p_min_)); // (12), E_C(rho0) = 0
      volume.add(m / rho);
      r.max_speed = std::max(r.max_speed, P.u[i].norm());
      const double p = terms::pressure(rho, rho0_, c0_, p_min_);
      r.max_p = std::max(r.max_p, p);
      r.min_p = std::min(r.min_p, p);
    }
    std::array<ExactSum, 4> sums{E_K, E_P, E_C, volume};
    sync().sum(sums.data(), sums.size());
    double extrema[3] = {r.max_speed, r.max_p, -r.min_p};
    sync().max(extrema, 3);
    r.max_speed = extrema[0];
    r.max_p = extrema[1];
    r.min_p = -extrema[2];
    r.E_K = sums[0].value();
    r.E_P = sums[1].value();
    r.E_C = sums[2].value();
    r.volume = sums[3].value();
    r.E_total = r.E_K + r.E_P + r.E_C;
    return r;
  }

  double rho0_ = 1, c0_ = 1, p_min_ = -INFINITY, g_ = 9.81, dE_ = 1;
  bool turning_ = false;
  double E0_ = 0, V0_ = 0, M_ = 0;
  double E_tank0_ = 0; // J, E_K_tank + E_spring at t = 0 (the frame term is 0: the tank starts at rest)
  PowerArray integrals_{};
  LocalSync<Dim> local_sync_;
  const HaloSync<Dim>* sync_ = nullptr; // null: one process
  const HaloSync<Dim>& sync() const { return sync_ ? *sync_ : local_sync_; }
};

} // namespace sloshsph

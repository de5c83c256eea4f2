#pragma once
// The tank on springs (docs/motion_laws.md, `spring_mass`): one vertical degree of freedom whose
// acceleration comes from the spring, the structural damping, gravity and the liquid's force F_z of
// the same RK4 stage. Unlike a MotionLaw it has a state (z, w) that the integrator advances together
// with the particles (time/rk4.hpp); this file holds the right-hand side, its energies and the
// Coulomb stick rule, and no particle type, so that the tank tests build on their own.
//
// Equation of motion (eq. S1 of docs/motion_laws.md), up positive, x = z - A_r the displacement from
// the static equilibrium, M = M_s + M_l the total moving mass:
//   M_s dw/dt = -k x - c w - F_c sgn(w) + (F_z + M_l g)
// The spring carries the preload M g, so gravity on the tank (-M_s g), the preload and the weight of
// a liquid at rest (F_z = -M_l g) cancel at x = 0: the static equilibrium of the filled tank is x = 0.
#include <string>

#include "core/config.hpp"
#include "tank/motion.hpp"

namespace sloshsph {

// The integrated state: z (m) displacement of the tank from its position at t = 0 (up positive,
// like every law: the release position is z = 0 and the equilibrium z = A_r), w = dz/dt (m/s).
struct TankDof {
  double z = 0, w = 0;
};

struct SpringMassParams {
  double mass_tank = 0;   // kg (kg/m in 2D), M_s: the moving structure, liquid excluded (> 0)
  double mass_liquid = 0; // kg (kg/m in 2D), M_l (>= 0)
  double stiffness = 0;   // N/m (per m of width in 2D), k (> 0)
  double damping = 0;     // N s/m, c (>= 0): linear viscous structural damping
  double friction = 0;    // N, F_c (>= 0): Coulomb (dry) friction, static = kinetic
  double amplitude = 0;   // m, A_r: released at rest from x = -A_r (z = 0)
  double t_release = 0;   // s, held at z = 0 until then
  double gravity = 9.81;  // m/s^2
};

// The parameters of a case: M from motion.mass, or motion.stiffness / (2 pi f0)^2, or
// motion.mass_ratio x M_l; k = M (2 pi f0)^2 unless given; c = 2 zeta_s M 2 pi f0; F_c = mu M g.
// Throws std::runtime_error when M <= M_l (no structure left) or a parameter is out of range.
SpringMassParams spring_mass_params(const MotionConfig& cfg, double liquid_mass, double gravity);

// The tank acceleration at t = 0 (m/s^2), for the initial hydrostatic state: 0 when held
// (t_release > 0) or when friction holds it, else that of a rigid liquid released from -A_r:
// (k A_r - F_c sgn A_r) / M = (2 pi f0)^2 A_r - mu g sgn A_r (k / M = (2 pi f0)^2 in every case).
double spring_mass_initial_acceleration(const MotionConfig& cfg, double gravity);

class SpringMass {
 public:
  explicit SpringMass(const SpringMassParams& p); // throws std::runtime_error on bad parameters

  // The tank state of an RK4 stage: {z, v = w, a = dw/dt} from eq. (S1) with the liquid force F_z
  // (N, force of the liquid on the tank) of that stage. `held` (the step starts before t_release):
  // clamped, a = 0. At w == 0 exactly the friction is static: a = 0 while |F| <= F_c, F the sum of
  // the other forces; otherwise it opposes F.
  TankState state(bool held, const TankDof& y, double F_z) const;
  // Coulomb stick rule, applied after each step (w_before: w at the step's start): if w reached or
  // crossed zero in the step and |F(x, w = 0)| <= F_c, the tank stops: w = 0. Returns true then.
  bool stick(TankDof& y, double w_before, double F_z) const;

  // Powers of the structural damping, rates of change of the tank's energy (W, <= 0).
  double viscous_power(double w) const { return -p_.damping * w * w; }
  double coulomb_power(double w) const { return -p_.friction * (w < 0 ? -w : w); }
  // Energies (J): spring + gravity of the moving mass about the equilibrium, 1/2 k x^2 (the preload
  // and M g z add up to that plus a constant), and the structure's kinetic energy 1/2 M_s w^2.
  double spring_energy(const TankDof& y) const {
    const double x = y.z - p_.amplitude;
    return 0.5 * p_.stiffness * x * x;
  }
  double kinetic_energy(const TankDof& y) const { return 0.5 * p_.mass_tank * y.w * y.w; }

  const SpringMassParams& params() const { return p_; }
  double release_time() const { return p_.t_release; }
  std::string describe() const; // one line, with units

 private:
  double other_forces(const TankDof& y, double F_z) const; // N, all but friction

  SpringMassParams p_;
};

// RK4 of the tank state, stage by stage with the tableau of core/rk4_tableau.hpp, so that the
// coupled integrator (time/rk4.hpp) and the uncoupled tests advance it the same way.
class TankRK4 {
 public:
  void start(const TankDof& y0);
  // Adds the rate of stage s (dz/dt = rate.v, dw/dt = rate.a) with its weight; for s < 3 returns the
  // state of stage s + 1, for s = 3 the end of the step.
  TankDof stage(int s, double dt, const TankState& rate);

 private:
  TankDof y0_, acc_;
};

} // namespace sloshsph

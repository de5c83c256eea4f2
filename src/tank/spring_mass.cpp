#include "tank/spring_mass.hpp"

#include "core/rk4_tableau.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace sloshsph {

namespace {
[[noreturn]] void fail(const std::string& msg) { throw std::runtime_error("motion law spring_mass: " + msg); }
} // namespace

SpringMassParams spring_mass_params(const MotionConfig& cfg, double liquid_mass, double gravity) {
  const double w0 = 2 * std::numbers::pi * cfg.frequency;
  if (!(cfg.frequency > 0)) fail(fmt::format("frequency must be > 0 Hz (got {})", cfg.frequency));
  if (cfg.mass > 0 && cfg.stiffness > 0)
    fail("give motion.mass or motion.stiffness, not both (the other follows from motion.frequency)");
  double M = cfg.mass_ratio * liquid_mass;
  if (cfg.mass > 0) M = cfg.mass;
  if (cfg.stiffness > 0) M = cfg.stiffness / (w0 * w0);
  SpringMassParams p;
  p.mass_liquid = liquid_mass;
  p.mass_tank = M - liquid_mass;
  p.stiffness = M * w0 * w0;
  if (cfg.stiffness > 0) p.stiffness = cfg.stiffness;
  p.damping = 2 * cfg.damping_ratio * M * w0;
  p.friction = cfg.friction * M * gravity;
  p.amplitude = cfg.amplitude;
  p.t_release = cfg.t_release;
  p.gravity = gravity;
  if (!(p.mass_tank > 0))
    fail(
        fmt::format("the total moving mass M = {:g} kg must exceed the liquid mass {:g} kg (raise motion.mass, "
                    "motion.mass_ratio or motion.stiffness)",
                    M, liquid_mass));
  return p;
}

SpringMass::SpringMass(const SpringMassParams& p) : p_(p) {
  const auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(p.mass_tank) || !(p.mass_tank > 0)) fail(fmt::format("tank mass must be > 0 kg (got {})", p.mass_tank));
  if (!finite(p.mass_liquid) || p.mass_liquid < 0)
    fail(fmt::format("liquid mass must be >= 0 (got {})", p.mass_liquid));
  if (!finite(p.stiffness) || !(p.stiffness > 0)) fail(fmt::format("stiffness must be > 0 N/m (got {})", p.stiffness));
  if (!finite(p.damping) || p.damping < 0) fail(fmt::format("damping must be >= 0 (got {})", p.damping));
  if (!finite(p.friction) || p.friction < 0) fail(fmt::format("friction must be >= 0 (got {})", p.friction));
  if (!finite(p.amplitude)) fail("amplitude must be finite");
  if (!finite(p.t_release) || p.t_release < 0) fail(fmt::format("t_release must be >= 0 s (got {})", p.t_release));
}

// Eq. (S1) without friction: spring about the equilibrium, viscous damping, and the liquid's force
// with its static weight removed (the preload carries it).
double SpringMass::other_forces(const TankDof& y, double F_z) const {
  return -p_.stiffness * (y.z - p_.amplitude) - p_.damping * y.w + (F_z + p_.mass_liquid * p_.gravity);
}

TankState SpringMass::state(bool held, const TankDof& y, double F_z) const {
  if (held) return {y.z, 0.0, 0.0};
  const double F = other_forces(y, F_z), Fc = p_.friction;
  double a;
  if (y.w != 0) a = (F - (y.w > 0 ? Fc : -Fc)) / p_.mass_tank; // sliding: friction opposes w
  else if (std::abs(F) <= Fc) a = 0;                           // static friction holds the tank
  else a = (F - (F > 0 ? Fc : -Fc)) / p_.mass_tank;            // breaks away in the direction of F
  return {y.z, y.w, a};
}

bool SpringMass::stick(TankDof& y, double w_before, double F_z) const {
  if (p_.friction == 0 || w_before == 0) return false;
  const bool reversed = y.w == 0 || (y.w > 0) != (w_before > 0);
  if (!reversed) return false;
  if (std::abs(other_forces({y.z, 0.0}, F_z)) > p_.friction) return false;
  y.w = 0;
  return true;
}

double spring_mass_initial_acceleration(const MotionConfig& cfg, double gravity) {
  if (cfg.t_release > 0) return 0.0;
  const double w0 = 2 * std::numbers::pi * cfg.frequency;
  const double a_spring = w0 * w0 * cfg.amplitude, a_friction = cfg.friction * gravity;
  if (std::abs(a_spring) <= a_friction) return 0.0;
  return a_spring - (a_spring > 0 ? a_friction : -a_friction);
}

std::string SpringMass::describe() const {
  const double M = p_.mass_tank + p_.mass_liquid, w0 = std::sqrt(p_.stiffness / M);
  return fmt::format(
      "spring_mass: M_s dw/dt = -k (z - A_r) - c w - F_c sgn(w) + F_z + M_l g, coupled to the liquid; held at "
      "z = 0 until t_r = {:g} s, A_r = {:g} m, M = M_s + M_l = {:g} + {:g} kg, k = {:g} N/m "
      "(f0 = {:.6g} Hz with a rigid liquid), c = {:g} N s/m (zeta_s = {:.4g}), F_c = {:g} N",
      p_.t_release, p_.amplitude, p_.mass_tank, p_.mass_liquid, p_.stiffness, w0 / (2 * std::numbers::pi), p_.damping,
      p_.damping / (2 * M * w0), p_.friction);
}

void TankRK4::start(const TankDof& y0) {
  y0_ = y0;
  acc_ = {};
}

TankDof TankRK4::stage(int s, double dt, const TankState& rate) {
  const double w = rk4::weight[s];
  acc_.z += w * rate.v;
  acc_.w += w * rate.a;
  if (s == 3) return {y0_.z + dt * acc_.z, y0_.w + dt * acc_.w};
  const double a = rk4::advance[s] * dt;
  return {y0_.z + a * rate.v, y0_.w + a * rate.a};
}

} // namespace sloshsph

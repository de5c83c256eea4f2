#pragma once
// The tank frame of a rigid motion (docs/notes/rigid_motion.md, docs/motion_laws.md): its
// kinematics at one instant and the body force it puts on the liquid. In tank axes a particle at r
// with relative velocity u feels, per unit mass,
//   f_NI(r, u) = g_t - A - alpha x rho - Omega x (Omega x rho) - 2 Omega x u,   rho = r - r_O,
// with g_t gravity in tank axes, A the pivot's acceleration, Omega and alpha the angular velocity
// and acceleration (tank axes) and r_O the pivot. A tank that does not turn has the uniform
// g_eff = -g e_z - A of eq. (5). In 2D (the x-z plane) the tank turns about y only.
#include "core/types.hpp"
#include "tank/motion.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry> // cross

namespace sloshsph {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// At one instant, in tank axes but Q.
struct FrameKinematics {
  Mat3 Q = Mat3::Identity();  // tank axes -> inertial axes, R_z(yaw) R_y(pitch) R_x(roll)
  Vec3 Omega = Vec3::Zero();  // rad/s
  Vec3 alpha = Vec3::Zero();  // rad/s^2, dOmega/dt
  Vec3 A = Vec3::Zero();      // m/s^2, the pivot's acceleration
  Vec3 V = Vec3::Zero();      // m/s, the pivot's velocity
  Vec3 g_t = Vec3::Zero();    // m/s^2, gravity
  Vec3 X_dot = Vec3::Zero();  // m/s, the pivot's velocity in inertial axes
  Vec3 X_ddot = Vec3::Zero(); // m/s^2, its acceleration in inertial axes
};
// `g` is the magnitude of gravity (m/s^2), along -e_z of the inertial axes.
FrameKinematics frame_kinematics(const TankState& s, double g);

// A vector of the run's axes in 3D and back: (x, z) is (x, 0, z).
template <int Dim> Vec3 to_3d(const Vec<Dim>& v) {
  if constexpr (Dim == 3) return v;
  else return Vec3(v[0], 0.0, v[1]);
}
template <int Dim> Vec<Dim> from_3d(const Vec3& v) {
  if constexpr (Dim == 3) return v;
  else return Vec<Dim>(v[0], v[2]);
}

// The body force per unit mass on the liquid.
template <int Dim> struct BodyForce {
  // A tank that does not turn: the uniform g_eff = -g e_z - A, and A for P_NI. Implicit from
  // g_eff alone (A = 0 then, as the tests of the walls need).
  BodyForce(const Vec<Dim>& g_eff) : g(g_eff), A(Vec<Dim>::Zero()) {}
  BodyForce(const Vec<Dim>& g_eff, const Vec<Dim>& A_) : g(g_eff), A(A_) {}
  // A tank that turns about the pivot r_O (tank coordinates).
  BodyForce(const FrameKinematics& k, const Vec<Dim>& r_O)
      : g(from_3d<Dim>(k.g_t - k.A)), A(from_3d<Dim>(k.A)), turning(true), all_axes(true), Omega(k.Omega),
        alpha(k.alpha), g_t(from_3d<Dim>(k.g_t)), dg_t(from_3d<Dim>(-k.Omega.cross(k.g_t))), pivot(r_O) {}

  Vec<Dim> g;            // g_t - A: all but the terms in r and u (g_eff of a tank that does not turn)
  Vec<Dim> A;            // the pivot's acceleration
  bool turning = false;  // false: Omega, alpha, g_t, dg_t, pivot are not used
  bool all_axes = false; // the loads along x (and y) too, not z alone (a tank that translates or turns)
  Vec3 Omega = Vec3::Zero(), alpha = Vec3::Zero();
  Vec<Dim> g_t = Vec<Dim>::Zero(), dg_t = Vec<Dim>::Zero(); // gravity and its rate -Omega x g_t
  Vec<Dim> pivot = Vec<Dim>::Zero();

  // f_NI(r, 0): without Coriolis (what a particle at rest in the frame, or a wall, feels).
  Vec<Dim> at(const Vec<Dim>& r) const {
    if (!turning) return g;
    const Vec3 rho = to_3d<Dim>(Vec<Dim>(r - pivot));
    return g - from_3d<Dim>(alpha.cross(rho) + Omega.cross(Omega.cross(rho)));
  }
  // -2 Omega x u: no work, so not in P_NI.
  Vec<Dim> coriolis(const Vec<Dim>& u) const { return from_3d<Dim>(-2.0 * Omega.cross(to_3d<Dim>(u))); }
};

} // namespace sloshsph

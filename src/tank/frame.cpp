#include "tank/frame.hpp"

#include <cmath>

namespace sloshsph {

FrameKinematics frame_kinematics(const TankState& s, double g) {
  FrameKinematics k;
  const double phi = s.rotation[0].d, th = s.rotation[1].d, psi = s.rotation[2].d;
  const double dphi = s.rotation[0].v, dth = s.rotation[1].v, dpsi = s.rotation[2].v;
  const double d2phi = s.rotation[0].a, d2th = s.rotation[1].a, d2psi = s.rotation[2].a;
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(th), st = std::sin(th);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Mat3 Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, cf, -sf, 0, sf, cf;
  Ry << ct, 0, st, 0, 1, 0, -st, 0, ct;
  Rz << cp, -sp, 0, sp, cp, 0, 0, 0, 1;
  k.Q = Rz * Ry * Rx;
  // The angular velocity of Q = R_z(psi) R_y(theta) R_x(phi) in tank axes (Q^T dQ/dt = [Omega]x),
  // and its exact time derivative.
  k.Omega = Vec3(dphi - dpsi * st, dth * cf + dpsi * sf * ct, -dth * sf + dpsi * cf * ct);
  k.alpha = Vec3(d2phi - d2psi * st - dpsi * dth * ct,
                 d2th * cf - dth * dphi * sf + d2psi * sf * ct + dpsi * dphi * cf * ct - dpsi * dth * sf * st,
                 -d2th * sf - dth * dphi * cf + d2psi * cf * ct - dpsi * dphi * sf * ct - dpsi * dth * cf * st);
  k.X_dot = Vec3(s.lateral[0].v, s.lateral[1].v, s.v);
  k.X_ddot = Vec3(s.lateral[0].a, s.lateral[1].a, s.a);
  k.V = k.Q.transpose() * k.X_dot;
  k.A = k.Q.transpose() * k.X_ddot;
  k.g_t = k.Q.transpose() * Vec3(0, 0, -g);
  return k;
}

} // namespace sloshsph

// The kinematics of a turning tank (src/tank/frame): Omega and alpha of Q = R_z R_y R_x against
// finite differences of Q, and the body force's parts against their definitions.
#include "tank/frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sloshsph {
namespace {

// A motion with every axis moving: the angles and the pivot as smooth functions of t.
TankState state_at(double t) {
  TankState s(0.01 * std::sin(1.3 * t), 0.013 * std::cos(1.3 * t), -0.0169 * std::sin(1.3 * t));
  s.lateral[0] = {0.02 * t * t, 0.04 * t, 0.04};
  s.rotation[0] = {0.3 * std::sin(t), 0.3 * std::cos(t), -0.3 * std::sin(t)};
  s.rotation[1] = {0.2 * std::cos(2 * t), -0.4 * std::sin(2 * t), -0.8 * std::cos(2 * t)};
  s.rotation[2] = {0.5 * t + 0.1 * t * t, 0.5 + 0.2 * t, 0.2};
  return s;
}

TEST(Frame, OmegaAndAlphaAreTheDerivativesOfQ) {
  const double h = 1e-5;
  for (double t : {0.0, 0.4, 1.7, 3.1}) {
    const FrameKinematics k = frame_kinematics(state_at(t), 9.81);
    const FrameKinematics kp = frame_kinematics(state_at(t + h), 9.81), km = frame_kinematics(state_at(t - h), 9.81);
    // Q^T dQ/dt = [Omega]x, the skew matrix of the angular velocity in tank axes.
    const Mat3 W = k.Q.transpose() * (kp.Q - km.Q) / (2 * h);
    EXPECT_NEAR(W(2, 1), k.Omega[0], 1e-8) << t;
    EXPECT_NEAR(W(0, 2), k.Omega[1], 1e-8) << t;
    EXPECT_NEAR(W(1, 0), k.Omega[2], 1e-8) << t;
    EXPECT_NEAR((W + W.transpose()).norm(), 0.0, 1e-8) << t;
    EXPECT_LT(((kp.Omega - km.Omega) / (2 * h) - k.alpha).norm(), 1e-7) << t;
    EXPECT_NEAR((k.Q.transpose() * k.Q - Mat3::Identity()).norm(), 0.0, 1e-14);
    // Gravity, the pivot's velocity and acceleration in tank axes; dg_t/dt = -Omega x g_t.
    EXPECT_LT((k.Q * k.g_t - Vec3(0, 0, -9.81)).norm(), 1e-13);
    EXPECT_LT((k.Q * k.A - Vec3(0.04, 0, state_at(t).a)).norm(), 1e-15);
    EXPECT_LT(((kp.g_t - km.g_t) / (2 * h) + k.Omega.cross(k.g_t)).norm(), 1e-7) << t;
  }
}

TEST(Frame, TheBodyForceHasEachPartOfTheRotatingFrame) {
  const FrameKinematics k = frame_kinematics(state_at(0.7), 9.81);
  const Vec<3> pivot(0.1, 0.2, 0.0), r(0.4, -0.1, 0.3), u(0.5, 0.2, -0.7);
  const BodyForce<3> f(k, pivot);
  const Vec3 rho = r - pivot;
  const Vec3 expected = k.g_t - k.A - k.alpha.cross(rho) - k.Omega.cross(k.Omega.cross(rho));
  EXPECT_LT((f.at(r) - expected).norm(), 1e-14);
  EXPECT_LT((f.coriolis(u) + 2 * k.Omega.cross(u)).norm(), 1e-15);
  EXPECT_NEAR(u.dot(f.coriolis(u)), 0.0, 1e-15); // Coriolis does no work
  // A tank that does not turn: the uniform g_eff, whatever r.
  const BodyForce<2> still(Vec<2>(0.0, -9.81));
  EXPECT_EQ(still.at(Vec<2>(0.3, 0.1)), Vec<2>(0.0, -9.81));
  // In 2D the tank turns about y: (x, z) stays in the plane.
  TankState pitch;
  pitch.rotation[1] = {0.1, 0.5, 2.0};
  const BodyForce<2> p(frame_kinematics(pitch, 1.0), Vec<2>(0.5, 0.0));
  const Vec<2> r2(0.9, 0.3);
  const Vec3 rho2(0.4, 0, 0.3), Om(0, 0.5, 0), al(0, 2.0, 0);
  const Vec3 g_t = frame_kinematics(pitch, 1.0).g_t;
  const Vec3 e = g_t - al.cross(rho2) - Om.cross(Om.cross(rho2));
  EXPECT_LT((p.at(r2) - Vec<2>(e[0], e[2])).norm(), 1e-15);
  EXPECT_NEAR(g_t[1], 0.0, 1e-17);
}

} // namespace
} // namespace sloshsph

#pragma once
// Static meniscus against one vertical wall (Laplace-Young), docs/scheme.md, section 7.3. Used only to
// shape the initial free surface: surface tension is not modelled after t = 0.
//
//   capillary length   l_c = sqrt(sigma / (rho0 g))
//   rise at the wall   h0  = l_c sqrt(2 (1 - sin theta))
//   profile, implicit  x   = l_c [acosh(2 l_c / z) - acosh(2 l_c / h0)]
//                            - sqrt(4 l_c^2 - z^2) + sqrt(4 l_c^2 - h0^2)
// with z the height above the flat far-field level at distance x from the wall.
// For theta > 90 deg (non-wetting) the profile is the mirror image: a depression of the same
// shape as for 180 deg - theta, so wall_rise() and rise() are negative.

namespace sloshsph {

struct Meniscus {
  double sigma;     // N/m, surface tension
  double rho0;      // kg/m^3, liquid density
  double g;         // m/s^2, gravity
  double theta_deg; // deg, static contact angle at the wall, in [0, 180]

  // m. Throws std::invalid_argument for sigma < 0, rho0 <= 0, g <= 0 or non-finite values.
  double capillary_length() const;
  // m, h0 (signed: < 0 for theta > 90 deg). Throws std::invalid_argument for theta outside
  // [0, 180] deg.
  double wall_rise() const;
  // m, z(x) for x >= 0 (m) from the wall: h0 at x = 0 (and for x < 0), monotone towards 0, and
  // exactly 0 for theta = 90 deg and beyond the distance where |z| < 1e-12 l_c.
  double rise(double x_from_wall) const;
  // m: rise(x) is exactly 0 for every x > 0 with x >= extent() (0 when there is no meniscus).
  double extent() const;
};

} // namespace sloshsph

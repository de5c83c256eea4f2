#include "tank/meniscus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sloshsph {

namespace {

// Distance from the wall at which the profile has height z, for 0 < z <= h0 <= sqrt(2) l.
double distance_of_height(double z, double l, double h0) {
  return l * (std::acosh(2 * l / z) - std::acosh(2 * l / h0)) - std::sqrt(4 * l * l - z * z) +
         std::sqrt(4 * l * l - h0 * h0);
}

// Minimal height resolved: below it rise() returns 0.
constexpr double kMinRelHeight = 1e-12;

} // namespace

double Meniscus::capillary_length() const {
  if (!(std::isfinite(sigma) && std::isfinite(rho0) && std::isfinite(g)) || sigma < 0 || rho0 <= 0 || g <= 0)
    throw std::invalid_argument(
        "meniscus: need sigma >= 0 N/m, rho0 > 0 kg/m^3, g > 0 m/s^2 (got "
        "sigma = " +
        std::to_string(sigma) + ", rho0 = " + std::to_string(rho0) + ", g = " + std::to_string(g) + ")");
  return std::sqrt(sigma / (rho0 * g));
}

double Meniscus::wall_rise() const {
  if (!std::isfinite(theta_deg) || theta_deg < 0 || theta_deg > 180)
    throw std::invalid_argument("meniscus: contact angle must lie in [0, 180] deg (got " + std::to_string(theta_deg) +
                                ")");
  const double l = capillary_length();
  if (theta_deg == 90) return 0.0;
  // The depression for theta > 90 deg is the mirror of the rise for 180 deg - theta.
  const double theta = std::min(theta_deg, 180 - theta_deg) * std::numbers::pi / 180;
  const double h0 = l * std::sqrt(2 * (1 - std::sin(theta)));
  return theta_deg < 90 ? h0 : -h0;
}

double Meniscus::extent() const {
  const double h0 = std::abs(wall_rise());
  const double l = capillary_length();
  if (h0 == 0 || l == 0 || h0 <= kMinRelHeight * l) return 0.0;
  return distance_of_height(kMinRelHeight * l, l, h0); // the cut-off of rise()
}

double Meniscus::rise(double x) const {
  const double h0_signed = wall_rise();
  const double l = capillary_length();
  if (h0_signed == 0 || l == 0) return 0.0;
  const double sign = h0_signed > 0 ? 1.0 : -1.0;
  const double h0 = std::abs(h0_signed);
  if (x <= 0) return h0_signed;

  const double z_min = kMinRelHeight * l;
  if (h0 <= z_min || x >= distance_of_height(z_min, l, h0)) return 0.0;

  // Solve f(y) = X(e^y) - x = 0 for y = ln z in [ln z_min, ln h0]. X decreases as z grows, and
  // for small z X ~ -l ln z, so f is nearly linear in y: safeguarded Newton converges in a few
  // steps; a bisection step is taken whenever Newton would leave the bracket.
  double lo = std::log(z_min), hi = std::log(h0); // f(lo) > 0 > f(hi) (f(hi) = -x)
  // Starting guess from the small-z asymptote
  //   X ~ l [ln(4 l / z) - acosh(2 l / h0)] - 2 l + sqrt(4 l^2 - h0^2).
  double y = std::log(4 * l) - (x + 2 * l - std::sqrt(4 * l * l - h0 * h0)) / l - std::acosh(2 * l / h0);
  if (!(y > lo && y < hi)) y = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double z = std::exp(y);
    const double f = distance_of_height(z, l, h0) - x;
    if (f == 0) break;
    if (f > 0) lo = y;
    else hi = y;
    // dX/dy = z dX/dz = (z^2 - 2 l^2) / sqrt(4 l^2 - z^2)  (< 0, zero only at z = sqrt(2) l).
    const double df = (z * z - 2 * l * l) / std::sqrt(4 * l * l - z * z);
    double y_new = df < 0 ? y - f / df : 0.5 * (lo + hi);
    if (!(y_new > lo && y_new < hi)) y_new = 0.5 * (lo + hi);
    if (std::abs(y_new - y) <= 4 * std::numeric_limits<double>::epsilon() * std::abs(y) ||
        hi - lo <= 4 * std::numeric_limits<double>::epsilon() * std::abs(lo)) {
      y = y_new;
      break;
    }
    y = y_new;
  }
  const double z = std::exp(y);
  return z < z_min ? 0.0 : sign * std::min(z, h0);
}

} // namespace sloshsph

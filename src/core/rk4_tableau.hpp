#pragma once
// The classical four-stage Runge-Kutta tableau (docs/scheme.md, section 4.1), in one place for every state
// the code integrates: the particles (time/rk4.hpp) and the spring-mounted tank
// (tank/spring_mass.hpp). Stage s + 1 is evaluated at y0 + advance[s] dt k_s (time t + advance[s] dt);
// the step is y0 + dt sum_s weight[s] k_s.
#include <array>

namespace sloshsph::rk4 {

inline constexpr std::array<double, 4> weight = {1.0 / 6, 2.0 / 6, 2.0 / 6, 1.0 / 6};
inline constexpr std::array<double, 3> advance = {0.5, 0.5, 1.0};

} // namespace sloshsph::rk4

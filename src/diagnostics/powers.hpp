#pragma once
// The quantities the scheme evaluates at every RK stage from the same numbers as the rates
// (docs/scheme.md, section 6), and which the integrator integrates with the RK4 weights of the state.
// Sign convention: a power is the rate of change of E_K + E_P + E_C that the term causes (W);
// dissipation powers are <= 0.
#include <array>
#include <cstddef>
#include <string_view>

namespace sloshsph {

enum Power : std::size_t {
  P_inviscid_fluid,  // pressure work on E_K + compression of E_C, fluid-fluid pairs: round-off zero
  P_wall_pressure,   // the same, fluid-ghost pairs: work of the wall pressure (P_ext part)
  P_viscous,         // resolved viscous power, mu part of (13), fluid and wall pairs
  P_turbulent,       // sub-grid power, mu^T_ij part of (13), fluid and wall pairs
  P_viscous_wall,    // the fluid-ghost part of P_viscous + P_turbulent (wall friction; already in both)
  P_diffusion,       // density diffusion (14): sum_i V_i (p_i / rho_i) D_i
  P_shifting,        // P(du): ALE continuity + ALE momentum + potential energy moved by du
  P_shift_mass,      // the ALE-continuity part of P_shifting (already in it)
  P_shift_potential, // the potential-energy part sum m g dw of P_shifting (already in it)
  P_non_inertial,    // P_NI = sum_i m_i u_i . f_NI = -a_tank sum_i m_i w_i
  P_wall_clip,       // energy change (J, booked directly, not a rate) of particles put back inside
                     // the tank after crossing a wall: the safety net of docs/scheme.md, section 5
  P_load_work,       // F_z v_tank (W_ext = -integral of this)
  P_load_work_dyn,   // F_z^dyn v_tank (W_ext^dyn = -integral of this)
  // The spring-mounted tank (tank/spring_mass.hpp; zero for a prescribed motion): rates of change
  // of the tank's energy, <= 0, and energies booked directly (J) like P_wall_clip.
  P_struct_viscous, // -c w^2 of the structural viscous damping
  P_struct_coulomb, // -F_c |w| of the Coulomb friction, plus the energy the stick rule removes
  P_clip_frame,     // (J) change of w_tank sum m w (the liquid's kinetic energy of the frame
                    // motion) by the particles put back inside the tank
  // A tank that turns (tank/frame.hpp): E_P = -sum m g_t . r changes as gravity turns in tank
  // axes, -sum m (dg_t/dt) . r. Last, so that checkpoints of earlier versions read (as zero).
  P_gravity_turn,
  n_powers
};

using PowerArray = std::array<double, n_powers>;

// Integrated into the liquid's closure: everything but the wall-friction subset, the load works and
// the tank's own powers.
inline bool in_closure(std::size_t k) {
  return k != P_viscous_wall && k != P_shift_mass && k != P_shift_potential && k != P_load_work &&
         k != P_load_work_dyn && k != P_struct_viscous && k != P_struct_coulomb && k != P_clip_frame;
}

// Integrated into the closure of the tank + spring + liquid system: the liquid's closure powers but
// P_NI (in the inertial frame it cancels against the frame terms), and the tank's own.
inline bool in_system_closure(std::size_t k) {
  return (in_closure(k) && k != P_non_inertial) || k == P_struct_viscous || k == P_struct_coulomb || k == P_clip_frame;
}

inline constexpr std::array<std::string_view, n_powers> power_names = {
    "P_inviscid_fluid", "P_wall_pressure",  "P_viscous",         "P_turbulent",    "P_viscous_wall", "P_diffusion",
    "P_shifting",       "P_shift_mass",     "P_shift_potential", "P_non_inertial", "E_wall_clip",    "Fz_v_tank",
    "Fz_dyn_v_tank",    "P_struct_viscous", "P_struct_coulomb",  "E_clip_frame",   "P_gravity_turn"};

} // namespace sloshsph

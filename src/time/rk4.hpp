#pragma once
// Classical four-stage Runge-Kutta on (r, u, rho) of the owned particles, with the stage powers
// integrated by the same weights, so running energies are consistent with the state to the
// order of the scheme (docs/scheme.md, sections 4 and 6). The first stage is evaluated by the caller
// (its rates also fix dt, eq. 10, and feed the observers); step() does stages 2 to 4. Each
// stage's rates are folded into the running sum as soon as they are known, so one rates buffer
// serves all four stages: the caller's k1 is overwritten.
// A spring-mounted tank (tank/spring_mass.hpp) is advanced in the same stages: its rate at each
// stage is the tank state that stage's evaluation reports (StageReport::tank, from that stage's F_z).
#include "core/rk4_tableau.hpp"
#include "diagnostics/powers.hpp"
#include "particles/particles.hpp"
#include "scheme/delta_les_sph.hpp"
#include "tank/spring_mass.hpp"

#include <array>

namespace sloshsph {

template <int Dim> class RK4 {
 public:
  // eval(t_stage, tank_stage, rates, report) evaluates the right-hand side at the state stored in P
  // and, when `tank` is not null (a coupled tank, advanced here too), at the tank state tank_stage.
  template <class Eval> void step(Particles<Dim>& P, double t, double dt, Rates<Dim>& k, const StageReport& rep1,
                                  PowerArray& integrals, TankDof* tank, Eval&& eval) {
    const std::size_t n = P.n_owned;
    r0_.assign(P.r.begin(), P.r.begin() + n);
    u0_.assign(P.u.begin(), P.u.begin() + n);
    rho0_.assign(P.rho.begin(), P.rho.begin() + n);
    acc_.resize(n);
    PowerArray acc_pw{};
    constexpr const std::array<double, 4>& weight = rk4::weight;
    constexpr const std::array<double, 3>& advance = rk4::advance; // y_{s+1} = y0 + advance[s] dt k_s
    TankRK4 tank_rk;
    TankDof y_tank;
    if (tank) tank_rk.start(*tank);
    const StageReport* rep = &rep1;
    for (int s = 0; s < 4; ++s) {
      for (std::size_t q = 0; q < n_powers; ++q) acc_pw[q] += weight[s] * rep->powers[q];
      const double w = weight[s];
      const bool first = s == 0;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        if (first) {
          acc_.dr[i] = w * k.dr[i];
          acc_.du[i] = w * k.du[i];
          acc_.drho[i] = w * k.drho[i];
        } else {
          acc_.dr[i] += w * k.dr[i];
          acc_.du[i] += w * k.du[i];
          acc_.drho[i] += w * k.drho[i];
        }
      }
      if (tank) y_tank = tank_rk.stage(s, dt, rep->tank); // stage s + 1, or the end of the step
      if (s == 3) break;
      const double a = advance[s] * dt;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        P.r[i] = r0_[i] + a * k.dr[i];
        P.u[i] = u0_[i] + a * k.du[i];
        P.rho[i] = rho0_[i] + a * k.drho[i];
      }
      eval(t + a, tank ? &y_tank : nullptr, k, stage_report_[s]);
      rep = &stage_report_[s];
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      P.r[i] = r0_[i] + dt * acc_.dr[i];
      P.u[i] = u0_[i] + dt * acc_.du[i];
      P.rho[i] = rho0_[i] + dt * acc_.drho[i];
    }
    for (std::size_t q = 0; q < n_powers; ++q) integrals[q] += dt * acc_pw[q];
    if (tank) *tank = y_tank;
  }

 private:
  std::vector<Vec<Dim>> r0_, u0_;
  std::vector<double> rho0_;
  Rates<Dim> acc_;
  std::array<StageReport, 3> stage_report_;
};

} // namespace sloshsph

#pragma once
// The δ-LES-SPH right-hand side (paper section IV, eqs. 5-9) at one Runge-Kutta stage.
// evaluate() reads top to bottom as the data flows:
//   state equation -> wall ghosts -> neighbours -> gradient pass -> surface pass (detection,
//   shifting) -> rates pass (continuity, momentum, powers, wall loads). With hold_shifting (the
//   RK4 stages 2 to 4), du and the surface pass are skipped: the first stage's are kept.
// Every loop over particles writes only to its own particle i: results do not depend on the
// number of threads, and every sum over particles is done serially in index order.
#include "boundary/walls.hpp"
#include "core/config.hpp"
#include "core/stage_timer.hpp"
#include "core/types.hpp"
#include "diagnostics/powers.hpp"
#include "kernel/wendland.hpp"
#include "neighbours/neighbour_list.hpp"
#include "parallel/exact_sum.hpp"
#include "particles/particles.hpp"
#include "scheme/halo_sync.hpp"
#include "scheme/pair_kernels.hpp"
#include "tank/frame.hpp"
#include "tank/motion.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace sloshsph {

// Raised when a non-finite value appears; names the field and the particle.
struct NonFiniteError : std::runtime_error {
  NonFiniteError(const std::string& what, Id id_, std::string field_)
      : std::runtime_error(what), id(id_), field(std::move(field_)) {}
  Id id;
  std::string field;
};

// Rates of the owned particles.
template <int Dim> struct Rates {
  std::vector<Vec<Dim>> dr; // m/s, u + du
  std::vector<Vec<Dim>> du; // m/s^2, du/dt
  std::vector<double> drho; // kg/m^3/s
  void resize(std::size_t n) {
    dr.resize(n);
    du.resize(n);
    drho.resize(n);
  }
};

// What one stage evaluation reports besides the rates.
struct StageReport {
  PowerArray powers{};    // W, see diagnostics/powers.hpp
  double Fz_pairs = 0;    // N, force of the liquid on the tank from the fluid-ghost pairs
  double Fz_momentum = 0; // N, the same from the momentum balance -M (g + a) - sum m dw/dt
  // N, the horizontal forces along x and y (3D), from the pairs and from the momentum balance
  // -M A_x - sum m du_x/dt (A the tank's acceleration). Tank axes.
  double Fxy_pairs[2] = {0, 0}, Fxy_momentum[2] = {0, 0};
  // N m (N in 2D, about y), the moment of the liquid on the tank about the pivot from the pairs,
  // tank axes (a turning tank only).
  double moment[3] = {0, 0, 0};
  // N m, the same from the angular-momentum balance -sum (r - r_O) x m (du/dt - f_NI); it differs
  // from `moment` by the moment of the liquid's own pair forces (the ALE momentum term of (5)).
  double moment_balance[3] = {0, 0, 0};
  double max_acc = 0;  // m/s^2, max |du/dt| (for dt_a)
  double max_visc = 0; // Pa s, max (mu + mu^T_i) (for dt_v)
  // 1/s, max_i sum_j F_ij V_j (2 delta_ij + K (mu + mu^T_ij) / rho_i): the diagonal rate of the
  // explicit diffusion operators (6) and (8) as the particles actually stand (for dt_d).
  double max_stiffness = 0;
  std::size_t n_free_surface = 0;
  TankState tank; // the tank state the stage was evaluated with (set by the simulation)
};

// The run's constants of the scheme (SI units), one trivially copyable value: what a pass needs
// besides the particles, so that a device kernel can take it by value.
struct SchemeConstants {
  double dr, l, l2, skin;         // m: particle spacing, kernel support, l^2 (m^2), neighbour-list skin
  double r2_min;                  // m^2: pairs closer than sqrt(r2_min) = 1e-9 dr (coincident) have no direction
  double rho0, c0, p_min;         // eq. (3): reference density, sound speed, pressure floor
  double mu, g, K;                // dynamic viscosity, gravity, the constant 2 (dim + 2) of eq. (8)
  double CS_l2, Cd_l2;            // (C_S l)^2 and (C_delta l)^2 of the LES coefficients (6), (8)
  double mu_T_max, delta_max;     // the caps of mu^T_ij and delta_ij after eq. (8)
  double U_max, R, n_shift, W_dr; // eq. (9): the shifting speed, R, n and W(dr)
  bool shifting, diffusion, les, ale_difference, diagnostics;
  double lam_surface, lam_interior, lam_freeze, cos_normal; // the free-surface detection and du rule
  bool freeze_outside, keep_inward;
};
static_assert(std::is_trivially_copyable_v<SchemeConstants>);
SchemeConstants scheme_constants(const Config& cfg);

template <int Dim> class DeltaLesSph {
 public:
  explicit DeltaLesSph(const Config& cfg);

  // Computes the rates of P's owned particles at the state stored in P, with the frame's body
  // force f (tank/frame.hpp). Rebuilds ghosts and neighbours when the owned particles have moved
  // more than half the skin since the last build, otherwise moves the ghosts with them.
  void evaluate(Particles<Dim>& P, const WallModel<Dim>& walls, const BodyForce<Dim>& f, Rates<Dim>& rates,
                StageReport& report);

  // Moves evaluated rates from the vertical frame acceleration a_from to a_to: the body force -(g + a) e_z of
  // (5) in du/dt, P_NI, F_z^momentum and max |du/dt| follow; the ghosts keep their state (a coupled
  // tank learns its acceleration from this stage's F_z, which needs the ghosts first).
  void reframe(const Particles<Dim>& P, double a_from, double a_to, Rates<Dim>& rates, StageReport& report) const;

  // Effective gravity in the tank frame, for a tank accelerating at A: g_eff = -g e_z - A (eq. 5's
  // body force; -(g + a_tank) e_z for the paper's heave).
  Vec<Dim> g_eff(const Vec<Dim>& A) const { return -k_.g * e_z<Dim>() - A; }

  // hold = true: the next evaluations keep the shifting velocity du, the free-surface flags and
  // the normals of the last evaluation instead of computing them again (the RK4 stages 2 to 4 of
  // a step, scheme.shifting_per_step): the limiter and the thresholds of (9) and of the surface
  // treatment are not smooth in the state, and recomputing them within a step costs the energy
  // budget its closure (docs/equations.md, "Shifting once per step").
  void hold_shifting(bool hold) { hold_shifting_ = hold; }
  // The other ranks of a run split over processes (scheme/halo_sync.hpp); by default one process.
  // The object must outlive the scheme's use of it.
  void set_halo_sync(HaloSync<Dim>* sync) { sync_ = sync ? sync : &local_sync_; }

  const NeighbourList<Dim>& neighbours() const { return nl_; }
  // The caller reordered or replaced the owned particles: the next evaluate rebuilds.
  void invalidate_neighbours() { nl_.invalidate(); }
  double neighbour_builds() const { return builds_; }
  // Time per stage of evaluate() (ghosts, neighbours, passes) and neighbour pairs visited, summed.
  StageTimer& timer() { return timer_; }
  const StageTimer& timer() const { return timer_; }
  double pair_count() const { return pair_count_; }
  const WendlandC2<Dim>& kernel() const { return kernel_; }
  // <grad u>^L_i of (7), G(a,b) = d u_a / d x_b (1/s), of owned particle i at the state of the last
  // evaluate (recomputed, bitwise as in the gradient pass, which keeps only ||D||): snapshots, tests.
  Mat<Dim> velocity_gradient(const Particles<Dim>& P, std::size_t i) const;
  // Per-particle mu^T_i (Pa s), capped, as used in dt_v and written to snapshots.
  double mu_T(double normD) const;
  // Per-particle diagnostics of the last rates pass (owned particles, only with
  // output.particle_powers, else empty; snapshots): the power of the
  // fluid-ghost pressure pairs (W), the shifting power (W), the diffusion rate of dt_d (1/s), |du/dt|.
  struct ParticleDiagnostics {
    std::vector<double> wall_power, shift_power, stiffness, acceleration;
  };
  const ParticleDiagnostics& particle_diagnostics() const { return diag_; }

  // Throws NonFiniteError naming the first owned particle whose r, u or rho is not finite (or rho <= 0).
  void check_state(const Particles<Dim>& P) const;
  // The passes, public so that tests can exercise them one by one.
  void equation_of_state(Particles<Dim>& P) const;
  void gradient_pass(Particles<Dim>& P);
  void surface_pass(Particles<Dim>& P, const WallModel<Dim>& walls);
  void rates_pass(const Particles<Dim>& P, const BodyForce<Dim>& f, Rates<Dim>& rates, StageReport& report) const;

 private:
  // An owned or halo particle, or a purely periodic image (no mirrored axis): a fluid-fluid pair.
  static bool fluid(const Particles<Dim>& P, std::size_t j) { return j < P.wall_begin() || P.kind[j] != WallImage; }

  // Row i's walk over its neighbours within l (neighbours/support_row.hpp), the pair kernels' own.
  SupportRow<Dim> support_row(const Particles<Dim>& P, std::size_t i, double r2_min) const {
    return SupportRow<Dim>(nl_.row(i), P.r[0].data(), i, r2_min, k_.l2, plates_);
  }
  // The walls' opaque plates at the last evaluate or surface_pass (WallModel::plate_view; null: none).
  const PlateView<Dim>* plates_ = nullptr;
  SchemeConstants k_; // the run's constants (W_dr set once the kernel is known)
  WendlandC2<Dim> kernel_;
  NeighbourList<Dim> nl_;
  // Scratch of the owned particles, kept between calls to avoid reallocation.
  using SymMat = std::array<double, Dim*(Dim + 1) / 2>; // upper triangle, row by row
  static SymMat pack(const Mat<Dim>& A);
  static Mat<Dim> unpack(const SymMat& s);
  std::vector<SymMat> L_inv_;
  bool hold_shifting_ = false;
  LocalSync<Dim> local_sync_;
  HaloSync<Dim>* sync_ = &local_sync_;
  StageTimer timer_;
  double pair_count_ = 0;                             // pairs within l (not the skin's), summed over evaluations
  double builds_ = 0;                                 // neighbour-list builds
  static constexpr std::size_t reduction_block = 256; // particles per call of a pair kernel
  // The rates pass's global sums, one set per thread: exact sums (parallel/exact_sum.hpp), so
  // their bits depend neither on the thread count nor on how the particles are split over
  // processes (issue 53); the extrema and counts are exact anyway.
  struct StageSums {
    std::array<ExactSum, n_powers> powers;
    std::array<ExactSum, Dim> f_ghost, m_du; // sum V_i f_wall_i and sum m_i du_i/dt, per axis
    std::array<ExactSum, Dim> m_f;           // a turning tank: sum m_i f_NI(r_i, u_i), per axis
    std::array<ExactSum, 3> moment;          // a turning tank: sum V_i rho_i x f_wall_i
    std::array<ExactSum, 3> moment_balance;  // a turning tank: sum rho_i x m_i (du_i/dt - f_NI_i)
    ExactSum M;
    double max_acc = 0, max_visc = 0, max_stiffness = 0;
    std::size_t n_free_surface = 0;
    std::size_t bad = SIZE_MAX; // first particle with a non-finite rate
    void merge(const StageSums& o);
  };
  // What the pair kernels of one precision read (scheme/pair_kernels.hpp): the per-stage copies of
  // every particle and the constants rounded to that precision.
  template <class R> struct PairStore {
    using Real = R;
    PairInputs<Dim, Real> in;
    GradientKernelConstants<Real> gradient{};
    RatesKernelConstants<Real> rates{};
    PairFields<Dim, Real> fields(const Particles<Dim>& P, const PlateView<Dim>* plates) const {
      PairFields<Dim, Real> f = in.view(P.r.empty() ? nullptr : P.r[0].data(), P.rho.data());
      f.plates = plates;
      return f;
    }
  };
  // Calls fn with the store of the case's scheme.pair_precision.
  template <class Fn> decltype(auto) with_pairs(Fn&& fn) const {
    return double_pairs_ ? fn(pairs_double_) : fn(pairs_single_);
  }
  template <class Real> void init_pairs(PairStore<Real>& st);
  // The gradient pass for the terms::GradientTerms of Shifting and N4, with the store of its precision.
  template <bool Shifting, bool N4, class Store> void gradient_blocks(const Store& st, Particles<Dim>& P);
  // The rates pass for the terms of Terms (a terms::RatesTerms), with the store of its precision.
  template <class Terms, class Store> void rates_blocks(const Store& st, const Particles<Dim>& P,
                                                        const BodyForce<Dim>& f, Rates<Dim>& rates,
                                                        StageSums& total) const;
  void fill_state_inputs(const Particles<Dim>& P) const;
  void fill_gradient_inputs(const Particles<Dim>& P) const;
  bool double_pairs_ = false;
  mutable PairStore<float> pairs_single_;
  mutable PairStore<double> pairs_double_;
  mutable ParticleDiagnostics diag_;
};

extern template class DeltaLesSph<2>;
extern template class DeltaLesSph<3>;

} // namespace sloshsph

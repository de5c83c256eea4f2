#pragma once
// Prescribed motion of the tank: z_tank(t), v_tank(t), a_tank(t) (docs/scheme.md, sections 1.1
// and 7.1; docs/motion_laws.md), a translation along x and y and rotations about a pivot. The
// solver works in the tank frame (tank/frame.hpp has its body force); the energy budget needs the
// tank's velocity for W_ext (eq. 16, 18).
#include "core/types.hpp"

#include <memory>
#include <string>
#include <vector>

#include "core/config.hpp"

namespace sloshsph {

// Displacement of the tank bottom from its initial position (m), its velocity (m/s) and its
// acceleration (m/s^2); up is positive. v and a are always the exact derivatives of the z that
// the law represents (between its documented discontinuities).
struct TankState {
  TankState() = default;
  TankState(double z_, double v_, double a_) : z(z_), v(v_), a(a_) {} // the vertical motion alone
  double z = 0, v = 0, a = 0;
  // The translation along x and along y (3D) from the initial position ([motion_x], [motion_y]):
  // displacement (m), velocity (m/s), acceleration (m/s^2). Zero for a tank that only heaves.
  struct Axis {
    double d = 0, v = 0, a = 0;
  };
  Axis lateral[2];
  // The angles roll, pitch, yaw about the pivot (rad), their rates (rad/s) and second derivatives
  // (rad/s^2): Q = R_z(yaw) R_y(pitch) R_x(roll) turns tank axes into inertial ones. In the axis
  // fields d is the angle. The lateral and vertical motion above is then the pivot's, in inertial axes.
  Axis rotation[3];
};

// The tank's acceleration A as a vector of the run's axes (x, z in 2D; x, y, z in 3D), inertial
// axes (the tank's own while it does not turn).
template <int Dim> Vec<Dim> frame_acceleration(const TankState& t) {
  if constexpr (Dim == 3) return Vec<Dim>(t.lateral[0].a, t.lateral[1].a, t.a);
  else return Vec<Dim>(t.lateral[0].a, t.a);
}

class MotionLaw {
 public:
  virtual ~MotionLaw() = default;
  virtual TankState at(double t) const = 0; // t in s
  virtual std::string describe() const = 0; // one line for the log, with units
};

// Builds the law that cfg.law names. Throws std::runtime_error with a clear message for invalid
// parameters and unreadable or malformed tables. cfg.table_file is opened as given: the caller
// (io/case_file) resolves it relative to the case file.
std::unique_ptr<MotionLaw> make_motion_law(const MotionConfig& cfg);

// The same, checked against the run: a table that ends before cfg.end_time is refused (naming
// the file, its last time and end_time) unless cfg.motion.after_table = Hold. With a lateral law
// ([motion_x], [motion_y]) the law returned also fills TankState::lateral. What `run`, `info`
// and `restart` check before anything else, and what a Simulation builds.
std::unique_ptr<MotionLaw> make_motion_law(const Config& cfg);

// The law of one axis, as a MotionLaw whose z, v, a are that axis's d, v, a (in the case's units: m
// or deg); `axis` ("x", "y", "roll", "pitch", "yaw") names its section, motion_<axis>, in messages.
std::unique_ptr<MotionLaw> make_axis_law(const AxisLawConfig& cfg, const char* axis);

// ---- The laws themselves (make_motion_law is the usual entry point) ----------------------------

// The tank never moves.
class RestLaw final : public MotionLaw {
 public:
  TankState at(double t) const override;
  std::string describe() const override;
};

// a = a0 from t = 0: v = a0 t, z = a0 t^2 / 2 (before t = 0: at rest).
class ConstantLaw final : public MotionLaw {
 public:
  explicit ConstantLaw(double acceleration);
  TankState at(double t) const override;
  std::string describe() const override;

 private:
  double a0_;
};

// At rest until t_r, then z = A_r - A(t) cos(w (t - t_r)), w = 2 pi f0, with the envelope
//   Exponential: A = A_r exp(-(t - t_r) / tau)
//   Linear:      A = A_r max(0, 1 - (t - t_r) / tau)   (for t - t_r >= tau: z = A_r, at rest)
// v and a are the exact derivatives, envelope terms included.
class ReleaseLaw final : public MotionLaw {
 public:
  ReleaseLaw(double frequency, double t_release, double amplitude, EnvelopeKind envelope, double decay_time);
  TankState at(double t) const override;
  std::string describe() const override;

 private:
  double f0_, t_r_, A_r_, tau_, w_;
  EnvelopeKind envelope_;
};

// d = A (1 - cos(w s)), s = t - t_start, w = 2 pi f, for 0 <= s <= S = cycles / f (S infinite
// when cycles = 0); at rest at d = 0 before t_start and at d(S) after. v = A w sin(w s) is zero at
// both ends when cycles is a multiple of 1/2; a = A w^2 cos(w s) jumps at both, as the release
// law's does.
class HarmonicLaw final : public MotionLaw {
 public:
  HarmonicLaw(double amplitude, double frequency, double t_start, double cycles, std::string axis);
  TankState at(double t) const override;
  std::string describe() const override;

 private:
  double A_, f_, t0_, cycles_, w_;
  std::string axis_;
};

// A sampled law (times t_0 < ... < t_n-1, s; values z in m or a in m/s^2).
//   Displacement: natural cubic spline through (t_k, z_k); v = z', a = z''.
//   Acceleration: a linear between samples, integrated exactly (trapezoidal rule for v, the
//     matching cubic for z) from rest at z = 0 at t_0, then the least-squares linear trend of v
//     over [t_0, t_n-1] is removed (see motion.cpp and docs/motion_laws.md).
// Before t_0: z = z(t_0), at rest. At t_n-1 the law's own z, v, a; after it z = z(t_n-1), at
// rest (describe() says so; make_motion_law(Config) refuses it unless asked).
class TableLaw final : public MotionLaw {
 public:
  // `source` names the data in messages (the file path). Throws std::runtime_error if there are
  // fewer than 4 samples, sizes differ, a value is not finite or times do not strictly increase.
  TableLaw(std::vector<double> times, std::vector<double> values, TableColumn column, std::string source);
  // Reads the CSV file (see docs/motion_laws.md for the format); refuses what is not a regular
  // file (a FIFO or /dev/zero would never end).
  static TableLaw from_file(const std::string& path, TableColumn column);

  TankState at(double t) const override;
  std::string describe() const override;

  // Drift removed from an acceleration table: v was corrected by -(c0 + c1 (t - t_0)) (m/s and
  // m/s^2). Both zero for a displacement table.
  double drift_c0() const { return c0_; }
  double drift_c1() const { return c1_; }
  double last_time() const { return t_.back(); } // s
  const std::string& source() const { return source_; }
  // What the values are, for describe() and messages: "z" in "m" unless renamed (an axis law's
  // table: "x" in "m", "pitch" in "deg").
  void name_quantity(std::string name, std::string unit) {
    name_ = std::move(name);
    unit_ = std::move(unit);
  }
  const std::string& unit() const { return unit_; }

 private:
  std::vector<double> t_; // s
  std::vector<double> z_; // m, at the samples
  std::vector<double> v_; // m/s, at the samples (acceleration tables)
  std::vector<double> a_; // m/s^2: z'' at the samples (spline) or the sampled a (corrected)
  TableColumn column_;
  std::string source_;
  std::string name_ = "z", unit_ = "m";
  double c0_ = 0, c1_ = 0;
};

} // namespace sloshsph

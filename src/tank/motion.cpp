#include "tank/motion.hpp"

#include "core/printable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <fmt/format.h>

namespace sloshsph {

namespace {

[[noreturn]] void fail(const std::string& msg) { throw std::runtime_error(msg); }

void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) fail(fmt::format("motion law: {} must be finite (got {})", what, x));
}

} // namespace

// ---- Rest -------------------------------------------------------------------------------------

TankState RestLaw::at(double) const { return {}; }

std::string RestLaw::describe() const { return "rest: the tank does not move (z = v = a = 0)"; }

// ---- Constant ---------------------------------------------------------------------------------

ConstantLaw::ConstantLaw(double acceleration) : a0_(acceleration) { require_finite(a0_, "motion.acceleration"); }

TankState ConstantLaw::at(double t) const {
  // The acceleration acts from t = 0 on, t = 0 included, so the initial state is built with it.
  if (t < 0) return {};
  return {0.5 * a0_ * t * t, a0_ * t, a0_};
}

std::string ConstantLaw::describe() const {
  return fmt::format("constant: a = {:g} m/s^2 from t = 0 s (included), v = a t, z = a t^2/2", a0_);
}

// ---- Release ----------------------------------------------------------------------------------

ReleaseLaw::ReleaseLaw(double frequency, double t_release, double amplitude, EnvelopeKind envelope, double decay_time)
    : f0_(frequency), t_r_(t_release), A_r_(amplitude), tau_(decay_time), w_(2 * std::numbers::pi * frequency),
      envelope_(envelope) {
  require_finite(f0_, "motion.frequency");
  require_finite(t_r_, "motion.t_release");
  require_finite(A_r_, "motion.amplitude");
  require_finite(tau_, "motion.decay_time");
  if (f0_ <= 0) fail(fmt::format("motion law release: frequency must be > 0 Hz (got {})", f0_));
  if (tau_ <= 0) fail(fmt::format("motion law release: decay_time must be > 0 s (got {})", tau_));
  if (t_r_ < 0) fail(fmt::format("motion law release: t_release must be >= 0 s (got {})", t_r_));
}

TankState ReleaseLaw::at(double t) const {
  if (t < t_r_) return {};
  const double s = t - t_r_;
  // Envelope A(s) and its derivatives A', A''.
  double A, dA, d2A;
  if (envelope_ == EnvelopeKind::Exponential) {
    A = A_r_ * std::exp(-s / tau_);
    dA = -A / tau_;
    d2A = A / (tau_ * tau_);
  } else {
    if (s >= tau_) return {A_r_, 0.0, 0.0}; // the envelope has reached zero: rest at z = A_r
    A = A_r_ * (1 - s / tau_);
    dA = -A_r_ / tau_;
    d2A = 0;
  }
  const double c = std::cos(w_ * s), sn = std::sin(w_ * s);
  // z = A_r - A c;  z' = -A' c + A w sin;  z'' = -A'' c + 2 A' w sin + A w^2 c.
  return {A_r_ - A * c, -dA * c + A * w_ * sn, -d2A * c + 2 * dA * w_ * sn + A * w_ * w_ * c};
}

std::string ReleaseLaw::describe() const {
  const bool expo = envelope_ == EnvelopeKind::Exponential;
  return fmt::format(
      "release: at rest until t_r = {:g} s, then z = A_r - A(t) cos(2 pi f0 (t - t_r)), "
      "f0 = {:g} Hz (T = {:.6g} s), A_r = {:g} m, {} envelope A = {} with tau = {:g} s{}",
      t_r_, f0_, 1 / f0_, A_r_, expo ? "exponential" : "linear",
      expo ? "A_r exp(-(t - t_r)/tau)" : "A_r max(0, 1 - (t - t_r)/tau)", tau_,
      expo ? "" : fmt::format(" (at rest at z = A_r from t = {:g} s)", t_r_ + tau_));
}

// ---- Harmonic (a lateral law) ----------------------------------------------------------------

HarmonicLaw::HarmonicLaw(double amplitude, double frequency, double t_start, double cycles, std::string axis)
    : A_(amplitude), f_(frequency), t0_(t_start), cycles_(cycles), w_(2 * std::numbers::pi * frequency),
      axis_(std::move(axis)) {
  const std::string key = "motion_" + axis_ + ".";
  require_finite(A_, (key + "amplitude").c_str());
  require_finite(f_, (key + "frequency").c_str());
  require_finite(t0_, (key + "t_start").c_str());
  require_finite(cycles_, (key + "cycles").c_str());
  if (f_ <= 0) fail(fmt::format("motion law harmonic: {}frequency must be > 0 Hz (got {})", key, f_));
  if (t0_ < 0) fail(fmt::format("motion law harmonic: {}t_start must be >= 0 s (got {})", key, t0_));
  if (cycles_ < 0 || 2 * cycles_ != std::round(2 * cycles_))
    fail(
        fmt::format("motion law harmonic: {}cycles must be 0 (to the end) or a multiple of 1/2 "
                    "(so that the tank ends at rest), got {}",
                    key, cycles_));
}

TankState HarmonicLaw::at(double t) const {
  if (t < t0_) return {};
  // After the last cycle: at rest where it ended (d = 0 after whole cycles, 2 A after half ones).
  if (cycles_ > 0 && t > t0_ + cycles_ / f_) return {std::fmod(cycles_, 1.0) == 0 ? 0.0 : 2 * A_, 0.0, 0.0};
  const double c = std::cos(w_ * (t - t0_)), sn = std::sin(w_ * (t - t0_));
  return {A_ * (1 - c), A_ * w_ * sn, A_ * w_ * w_ * c};
}

std::string HarmonicLaw::describe() const {
  const bool angle = axis_ != "x" && axis_ != "y";
  return fmt::format("harmonic: {} = A (1 - cos(2 pi f (t - t0))), A = {:g} {}, f = {:g} Hz, t0 = {:g} s, {}", axis_,
                     A_, angle ? "deg" : "m", f_, t0_,
                     cycles_ > 0 ? fmt::format("{:g} cycles, then at rest from t = {:g} s", cycles_, t0_ + cycles_ / f_)
                                 : std::string("to the end of the run"));
}

// ---- Table ------------------------------------------------------------------------------------

namespace {

std::string_view trim(std::string_view s) {
  const auto ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

// Cells are separated by commas (or semicolons / tabs / blanks when a line has no comma).
std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const auto pos = line.find(',', start);
      cells.push_back(trim(line.substr(start, pos == std::string_view::npos ? pos : pos - start)));
      if (pos == std::string_view::npos) break;
      start = pos + 1;
    }
  } else {
    const auto seps = " \t;";
    std::size_t start = line.find_first_not_of(seps);
    while (start != std::string_view::npos) {
      const auto end = line.find_first_of(seps, start);
      cells.push_back(line.substr(start, end == std::string_view::npos ? end : end - start));
      start = end == std::string_view::npos ? end : line.find_first_not_of(seps, end);
    }
  }
  return cells;
}

bool parse_number(std::string_view cell, double& out) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty()) return false;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), out);
  return ec == std::errc() && ptr == cell.data() + cell.size() && std::isfinite(out);
}

const char* column_name(TableColumn c) {
  return c == TableColumn::Displacement ? "displacement (m)" : "acceleration (m/s^2)";
}

} // namespace

TableLaw TableLaw::from_file(const std::string& file, TableColumn column) {
  // Names and cells are printed escaped: a NUL byte would end the message there.
  const std::string path = printable(file);
  std::error_code ec;
  const auto type = std::filesystem::status(file, ec).type();
  // Opening a FIFO waits for a writer forever and /dev/zero never ends: only regular files.
  if (type != std::filesystem::file_type::regular && type != std::filesystem::file_type::not_found && !ec)
    fail(fmt::format("motion table '{}': not a regular file (a device, a FIFO, a socket or a folder)", path));
  std::ifstream in(file);
  if (!in) fail(fmt::format("motion table '{}': cannot open the file", path));
  std::vector<double> times, values;
  std::string line;
  int lineno = 0, last_data_line = 0;
  bool seen_first = false; // a first non-comment line has been read (header or data)
  while (std::getline(in, line)) {
    ++lineno;
    const std::string_view s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    const auto cells = split_cells(s);
    double t = 0, x = 0;
    const bool t_ok = cells.size() >= 1 && parse_number(cells[0], t);
    const bool x_ok = cells.size() >= 2 && parse_number(cells[1], x);
    if (!seen_first) {
      seen_first = true;
      bool any_numeric = false;
      for (const auto c : cells) {
        double dummy;
        any_numeric = any_numeric || parse_number(c, dummy);
      }
      if (!any_numeric) continue; // a header line of column names
    }
    if (cells.size() != 2)
      fail(fmt::format("motion table '{}', line {}: expected 2 columns (time in s, {}), found {}", path, lineno,
                       column_name(column), cells.size()));
    if (!t_ok)
      fail(fmt::format("motion table '{}', line {}: time cell '{}' is not a finite number", path, lineno,
                       printable(cells[0])));
    if (!x_ok)
      fail(fmt::format("motion table '{}', line {}: {} cell '{}' is not a finite number", path, lineno,
                       column_name(column), printable(cells[1])));
    if (!times.empty() && !(t > times.back()))
      fail(
          fmt::format("motion table '{}', line {}: time {:g} s does not increase strictly "
                      "(previous row, line {}: {:g} s)",
                      path, lineno, t, last_data_line, times.back()));
    times.push_back(t);
    values.push_back(x);
    last_data_line = lineno;
  }
  if (in.bad()) fail(fmt::format("motion table '{}', line {}: read error", path, lineno + 1));
  if (times.size() < 4)
    fail(
        fmt::format("motion table '{}', line {}: only {} data rows at the end of the file; at "
                    "least 4 are needed",
                    path, lineno, times.size()));
  return TableLaw(std::move(times), std::move(values), column, file);
}

TableLaw::TableLaw(std::vector<double> times, std::vector<double> values, TableColumn column, std::string source)
    : t_(std::move(times)), column_(column), source_(std::move(source)) {
  const std::size_t n = t_.size();
  if (values.size() != n)
    fail(fmt::format("motion table '{}': {} times but {} values", printable(source_), n, values.size()));
  if (n < 4) fail(fmt::format("motion table '{}': only {} samples; at least 4 are needed", printable(source_), n));
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t_[k]) || !std::isfinite(values[k]))
      fail(fmt::format("motion table '{}': sample {} is not finite", printable(source_), k));
    if (k > 0 && !(t_[k] > t_[k - 1]))
      fail(fmt::format("motion table '{}': time of sample {} ({:g} s) does not increase strictly", printable(source_),
                       k, t_[k]));
  }

  if (column_ == TableColumn::Displacement) {
    // Natural cubic spline: second derivatives M_k with M_0 = M_n-1 = 0, from the tridiagonal
    //   h_k-1 M_k-1 + 2 (h_k-1 + h_k) M_k + h_k M_k+1 = 6 [(z_k+1 - z_k)/h_k - (z_k - z_k-1)/h_k-1]
    // solved by the Thomas algorithm (diagonally dominant, no pivoting needed).
    z_ = std::move(values);
    a_.assign(n, 0.0);
    std::vector<double> diag(n, 1.0), rhs(n, 0.0), upper(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double hl = t_[k] - t_[k - 1], hr = t_[k + 1] - t_[k];
      const double lower = hl;
      double d = 2 * (hl + hr);
      double r = 6 * ((z_[k + 1] - z_[k]) / hr - (z_[k] - z_[k - 1]) / hl);
      // Eliminate the sub-diagonal entry with the previous (already reduced) row.
      const double m = lower / diag[k - 1];
      d -= m * upper[k - 1];
      r -= m * rhs[k - 1];
      diag[k] = d;
      upper[k] = hr;
      rhs[k] = r;
    }
    // Row n-1 is M = 0; back substitution.
    for (std::size_t k = n - 2; k >= 1; --k) a_[k] = (rhs[k] - upper[k] * a_[k + 1]) / diag[k];
    return;
  }

  // Acceleration: a is linear on each interval, so with s = t - t_k, h = t_k+1 - t_k and
  // j = (a_k+1 - a_k)/h,  v = v_k + a_k s + j s^2/2,  z = z_k + v_k s + a_k s^2/2 + j s^3/6.
  // At the nodes this is the trapezoidal rule for v and its exact cubic counterpart for z
  // (z_k+1 = z_k + h v_k + h^2 (2 a_k + a_k+1)/6), starting from rest at z = 0 at t_0.
  a_ = std::move(values);
  v_.assign(n, 0.0);
  z_.assign(n, 0.0);
  const double t0 = t_[0];
  double I0 = 0, I1 = 0; // integral of v and of v (t - t0) over [t_0, t_n-1]
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = t_[k + 1] - t_[k], j = (a_[k + 1] - a_[k]) / h;
    v_[k + 1] = v_[k] + 0.5 * h * (a_[k] + a_[k + 1]);
    z_[k + 1] = z_[k] + h * v_[k] + h * h * (2 * a_[k] + a_[k + 1]) / 6;
    const double int_v = z_[k + 1] - z_[k]; // int v ds
    const double h2 = h * h;
    const double int_sv = v_[k] * h2 / 2 + a_[k] * h2 * h / 3 + j * h2 * h2 / 8; // int s v ds
    I0 += int_v;
    I1 += (t_[k] - t0) * int_v + int_sv;
  }
  // Drift removal. Integrating a measured acceleration amplifies its errors: a constant bias
  // (accelerometer offset, a slightly tilted sensor, a gravity calibration error) becomes a
  // linear ramp in v and a parabola in z, and the unknown true initial velocity a constant in v.
  // Both are removed at once by subtracting the least-squares straight line c0 + c1 (t - t0)
  // from v, fitted in the continuous L2 sense over [t_0, t_n-1] (exact integrals of the
  // piecewise-quadratic v, so the fit does not depend on how densely a part of the record was
  // sampled). It uses the whole record rather than its two end samples, so noise at the ends
  // does not set the correction, and it leaves a record whose true velocity has no linear trend
  // (an oscillation that starts and ends at rest, with zero mean velocity) unchanged. To keep a,
  // v, z exact derivatives of each other the same correction is applied to all three:
  //   v -= c0 + c1 (t - t0),   a -= c1,   z -= c0 (t - t0) + c1 (t - t0)^2 / 2   (z(t_0) stays 0).
  // Consequence to keep in mind: the first normal equation makes the corrected v average to zero
  // over the record, so the corrected z ends where it started (z(t_n-1) = z(t_0) = 0). The
  // correction is right for records that start and end at the same level; a record that ends
  // elsewhere (the paper's release, from the bottom to rest at the mid level A_r) is distorted,
  // and should be given as a displacement table instead (docs/motion_laws.md).
  // Normal equations of min int (v - c0 - c1 s)^2 ds on [0, S]:  c0 S + c1 S^2/2 = I0,
  // c0 S^2/2 + c1 S^3/3 = I1.
  const double S = t_[n - 1] - t0;
  c1_ = 12 * (I1 - 0.5 * S * I0) / (S * S * S);
  c0_ = I0 / S - 0.5 * c1_ * S;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = t_[k] - t0;
    a_[k] -= c1_;
    v_[k] -= c0_ + c1_ * s;
    z_[k] -= c0_ * s + 0.5 * c1_ * s * s;
  }
}

TankState TableLaw::at(double t) const {
  const std::size_t n = t_.size();
  if (t <= t_[0]) return {z_[0], 0.0, 0.0};
  if (t > t_[n - 1]) return {z_[n - 1], 0.0, 0.0};
  // t = t_n-1 (a run that ends with its table) is the end of the last interval, not the hold.
  const std::size_t k =
      std::min(static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1, n - 2);
  const double h = t_[k + 1] - t_[k];
  if (column_ == TableColumn::Displacement) {
    const double A = (t_[k + 1] - t) / h, B = 1 - A;
    const double Mk = a_[k], Mk1 = a_[k + 1];
    const double z = A * z_[k] + B * z_[k + 1] + ((A * A * A - A) * Mk + (B * B * B - B) * Mk1) * h * h / 6;
    const double v = (z_[k + 1] - z_[k]) / h - (3 * A * A - 1) * h * Mk / 6 + (3 * B * B - 1) * h * Mk1 / 6;
    return {z, v, A * Mk + B * Mk1};
  }
  const double s = t - t_[k], j = (a_[k + 1] - a_[k]) / h;
  return {z_[k] + s * (v_[k] + s * (a_[k] / 2 + s * j / 6)), v_[k] + s * (a_[k] + s * j / 2), a_[k] + s * j};
}

std::string TableLaw::describe() const {
  const std::size_t n = t_.size();
  const double v_end = at(t_[n - 1]).v;
  std::string how = column_ == TableColumn::Displacement
                        ? std::string("displacement column, natural cubic spline (v = z', a = z'')")
                        : fmt::format(
                              "acceleration column, a linear between samples, integrated "
                              "from rest at z = 0, drift removed: "
                              "v -= c0 + c1 (t - {:g} s), a -= c1, with "
                              "c0 = {:.6g} m/s, c1 = {:.6g} m/s^2",
                              t_[0], c0_, c1_);
  const char* unit = unit_.c_str();
  return fmt::format(
      "table '{}': {} rows, t = {:g} .. {:g} s, {}; before t = {:g} s at rest at "
      "{} = {:.6g} {}; after t = {:g} s held at rest at {} = {:.6g} {} (v jumps from "
      "{:.3g} {}/s to 0)",
      printable(source_), n, t_[0], t_[n - 1], how, t_[0], name_, z_[0], unit, t_[n - 1], name_, z_[n - 1], unit, v_end,
      unit);
}

// ---- Factory ----------------------------------------------------------------------------------

std::unique_ptr<MotionLaw> make_motion_law(const MotionConfig& cfg) {
  switch (cfg.law) {
    case MotionLawKind::Rest:
      return std::make_unique<RestLaw>();
    case MotionLawKind::Constant:
      return std::make_unique<ConstantLaw>(cfg.acceleration);
    case MotionLawKind::Release:
      return std::make_unique<ReleaseLaw>(cfg.frequency, cfg.t_release, cfg.amplitude, cfg.envelope, cfg.decay_time);
    case MotionLawKind::Table:
      if (cfg.table_file.empty())
        fail(
            "motion law table: motion.table_file is empty (give a CSV of time and displacement "
            "or acceleration)");
      return std::make_unique<TableLaw>(TableLaw::from_file(cfg.table_file, cfg.table_column));
    case MotionLawKind::SpringMass:
      fail(
          "motion law spring_mass is coupled to the liquid, not prescribed: build a SpringMass "
          "(tank/spring_mass.hpp)");
  }
  fail("motion law: unknown law kind");
}

std::unique_ptr<MotionLaw> make_axis_law(const AxisLawConfig& cfg, const char* axis) {
  switch (cfg.law) {
    case AxisLawKind::Rest:
      return std::make_unique<RestLaw>();
    case AxisLawKind::Harmonic:
      return std::make_unique<HarmonicLaw>(cfg.amplitude, cfg.frequency, cfg.t_start, cfg.cycles, axis);
    case AxisLawKind::Table:
      if (cfg.table_file.empty()) fail(fmt::format("motion_{} law table: motion_{}.file is empty", axis, axis));
      auto table = std::make_unique<TableLaw>(TableLaw::from_file(cfg.table_file, cfg.table_column));
      const std::string a = axis;
      table->name_quantity(a, a == "x" || a == "y" ? "m" : "deg");
      return table;
  }
  fail("motion law: unknown lateral law kind");
}

namespace {

// A table that ends before the run does, unless it is to be held (`key`: the section of its keys).
void check_table_end(const MotionLaw& law, TableEnd after, const Config& cfg, const std::string& key) {
  const auto* table = dynamic_cast<const TableLaw*>(&law);
  // The run ends at end_time - eps (run/simulation.cpp): a table reaching that far covers it.
  const double eps = 1e-12 * std::max(1.0, cfg.end_time);
  if (table && after == TableEnd::Error && table->last_time() < cfg.end_time - eps)
    fail(
        fmt::format("{} table '{}' ends at t = {:.6g} s, before end_time = {:.6g} s: from there the "
                    "tank would be held at rest (v jumps from {:.3g} {}/s to 0); extend the table, "
                    "shorten end_time, or set {}.after_table = \"hold\" to hold it on purpose",
                    key, printable(table->source()), table->last_time(), cfg.end_time, table->at(table->last_time()).v,
                    table->unit(), key));
}

// The vertical law with the others: z, v, a from the first, TankState::lateral and ::rotation
// (angles from degrees to radians) from the others.
class RigidLaw final : public MotionLaw {
 public:
  static constexpr const char* names[5] = {"x", "y", "roll", "pitch", "yaw"};
  RigidLaw(std::unique_ptr<MotionLaw> vertical, std::unique_ptr<MotionLaw> axes[5]) : vertical_(std::move(vertical)) {
    for (int k = 0; k < 5; ++k) axes_[k] = std::move(axes[k]);
  }
  TankState at(double t) const override {
    TankState s = vertical_->at(t);
    constexpr double deg = std::numbers::pi / 180;
    for (int k = 0; k < 5; ++k)
      if (axes_[k]) {
        const TankState q = axes_[k]->at(t);
        if (k < 2) s.lateral[k] = {q.z, q.v, q.a};
        else s.rotation[k - 2] = {q.z * deg, q.v * deg, q.a * deg};
      }
    return s;
  }
  std::string describe() const override {
    std::string d = vertical_->describe();
    for (int k = 0; k < 5; ++k)
      if (axes_[k]) d += fmt::format("; {} {}: {}", k < 2 ? "along" : "in", names[k], axes_[k]->describe());
    return d;
  }

 private:
  std::unique_ptr<MotionLaw> vertical_, axes_[5];
};

} // namespace

std::unique_ptr<MotionLaw> make_motion_law(const Config& cfg) {
  auto law = make_motion_law(cfg.motion);
  check_table_end(*law, cfg.motion.after_table, cfg, "motion");
  std::unique_ptr<MotionLaw> axes[5];
  bool any = false;
  for (int k = 0; k < 5; ++k) {
    const AxisLawConfig& m = k < 2 ? cfg.motion.lateral[k] : cfg.motion.rotation[k - 2];
    if (m.law == AxisLawKind::Rest) continue;
    axes[k] = make_axis_law(m, RigidLaw::names[k]);
    check_table_end(*axes[k], m.after_table, cfg, std::string("motion_") + RigidLaw::names[k]);
    any = true;
  }
  if (!any) return law; // the tank only heaves: the law itself
  return std::make_unique<RigidLaw>(std::move(law), axes);
}

} // namespace sloshsph

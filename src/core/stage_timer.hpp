#pragma once
// Wall-clock time spent in each stage of the step, for the benchmark and the summary.
#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace sloshsph {

enum Stage : std::size_t {
  S_ghosts,
  S_neighbours,
  S_gradient,
  S_surface,
  S_rates,
  S_update,
  S_diagnostics,
  S_output,
  n_stages
};
inline constexpr std::array<std::string_view, n_stages> stage_names = {
    "ghosts",    "neighbour_search", "gradient_pass", "surface_pass",
    "rate_pass", "stage_update",     "diagnostics",   "output"};

class StageTimer {
 public:
  using clock = std::chrono::steady_clock;
  // Starts timing `s`; the time since the previous mark goes to the previous stage.
  void mark(Stage s) {
    const auto now = clock::now();
    if (running_) seconds_[current_] += std::chrono::duration<double>(now - last_).count();
    current_ = s;
    last_ = now;
    running_ = true;
  }
  void stop() {
    if (running_) seconds_[current_] += std::chrono::duration<double>(clock::now() - last_).count();
    running_ = false;
  }
  const std::array<double, n_stages>& seconds() const { return seconds_; }
  void reset() {
    seconds_.fill(0.0);
    running_ = false;
  }

 private:
  std::array<double, n_stages> seconds_{};
  Stage current_ = S_ghosts;
  clock::time_point last_;
  bool running_ = false;
};

} // namespace sloshsph

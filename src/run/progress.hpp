#pragma once
// The rate of simulated time for the progress line's ETA, over a recent window of wall time: the
// step size changes during a run (it shrinks after a release, when the liquid moves), so the
// rate since the start predicts a run's end too early or too late.
#include <deque>
#include <utility>

namespace sloshsph {

class RecentRate {
 public:
  explicit RecentRate(double window_s) : window_(window_s) {}
  // A sample: wall time (s) and simulated time (s), both non-decreasing.
  void add(double wall, double t) {
    if (samples_.empty() || wall >= samples_.back().first + window_ / 32) samples_.emplace_back(wall, t);
    // Keep the newest sample at or before the window's start: it begins the rate.
    while (samples_.size() > 1 && samples_[1].first <= wall - window_) samples_.pop_front();
  }
  // Simulated seconds per wall second from the window's start to (wall, t); 0 when unknown.
  double rate(double wall, double t) const {
    if (samples_.empty() || wall <= samples_.front().first) return 0.0;
    return (t - samples_.front().second) / (wall - samples_.front().first);
  }

 private:
  double window_;
  std::deque<std::pair<double, double>> samples_; // (wall, t), at most ~32 a window
};

} // namespace sloshsph

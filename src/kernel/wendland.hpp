#pragma once
// Wendland C2 kernel (docs/scheme.md, section 1.2). Support radius l, h = l/2, q = r/h:
//   W(r) = a_n (1 - q/2)^4 (2q + 1),  a_2 = 7/(4 pi h^2),  a_3 = 21/(16 pi h^3).
// The gradient is grad_i W_ij = F(r) r_ji with F(r) = -W'(r)/r >= 0, so it points from i towards j.
// F is finite at r = 0, which keeps coincident particles harmless.
#include "core/types.hpp"

#include <cmath>
#include <numbers>

namespace sloshsph {

template <int Dim> class WendlandC2 {
 public:
  explicit WendlandC2(double support_radius)
      : l_(support_radius), h_(support_radius / 2),
        a_(Dim == 2 ? 7.0 / (4.0 * std::numbers::pi * h_ * h_) : 21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)) {}

  double support() const { return l_; }
  double h() const { return h_; }

  double W(double r) const {
    const double q = r / h_;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return a_ * t * t * t * t * (2.0 * q + 1.0);
  }

  // dW/dr = -5 a_n q (1 - q/2)^3 / h.
  double dWdr(double r) const { return -F(r) * r; }

  // F(r) = -W'(r)/r = 5 a_n (1 - q/2)^3 / h^2.
  double F(double r) const {
    const double q = r / h_;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return 5.0 * a_ * t * t * t / (h_ * h_);
  }

  // grad_i W_ij for r_ji = r_j - r_i at distance r = |r_ji|.
  Vec<Dim> grad(const Vec<Dim>& r_ji, double r) const { return F(r) * r_ji; }

 private:
  double l_, h_, a_;
};

} // namespace sloshsph

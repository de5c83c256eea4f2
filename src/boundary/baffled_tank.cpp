#include "boundary/baffled_tank.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloshsph {

namespace {

// The point of the box [lo, hi] nearest to x.
template <int Dim> Vec<Dim> clamp_to(const BoundingBox<Dim>& b, const Vec<Dim>& x) {
  return x.cwiseMax(b.lo).cwiseMin(b.hi);
}

// x's lateral coordinates lie strictly inside plate p's opening.
template <int Dim> bool in_opening(const Plate<Dim>& p, const Vec<Dim>& x) {
  if (!p.open) return false;
  for (int a = 1; a < Dim; ++a)
    if (!(x[a] > p.lo[a] && x[a] < p.hi[a])) return false;
  return true;
}

} // namespace

template <int Dim> BaffledTank<Dim>::BaffledTank(const Vec<Dim>& size, std::vector<Plate<Dim>> plates)
    : box_(size), size_(size), plates_(std::move(plates)) {
  build();
}

template <int Dim>
BaffledTank<Dim>::BaffledTank(std::unique_ptr<CylinderTank<Dim>> cylinder, std::vector<Plate<Dim>> plates)
    : box_(cylinder->bounding_box().hi), cylinder_(std::move(cylinder)), size_(cylinder_->bounding_box().hi),
      plates_(std::move(plates)) {
  build();
}

template <int Dim> void BaffledTank<Dim>::build() {
  double face = 0; // the last face to the left
  for (Plate<Dim>& p : plates_) {
    if (!(p.x0 > face && p.x1 > p.x0 && p.x1 < size_[0]))
      throw std::invalid_argument("baffled tank: the plates must lie inside the box, apart, in increasing x");
    if (p.open) { // clipped to the box; an opening outside it is none
      for (int a = 1; a < Dim; ++a) {
        p.lo[a] = std::max(p.lo[a], 0.0);
        p.hi[a] = std::min(p.hi[a], size_[a]);
        p.open = p.open && p.lo[a] < p.hi[a];
      }
    }
    BoundingBox<Dim> compartment{Vec<Dim>::Zero(), size_};
    compartment.lo[0] = face;
    compartment.hi[0] = p.x0;
    pieces_.push_back(compartment);
    if (p.open) {
      BoundingBox<Dim> opening{p.lo, p.hi};
      opening.lo[0] = p.x0;
      opening.hi[0] = p.x1;
      pieces_.push_back(opening);
    }
    face = p.x1;
  }
  BoundingBox<Dim> last{Vec<Dim>::Zero(), size_};
  last.lo[0] = face;
  pieces_.push_back(last);
  closed_ = std::none_of(plates_.begin(), plates_.end(), [](const Plate<Dim>& p) { return p.open; });
}

template <int Dim> bool BaffledTank<Dim>::inside(const Vec<Dim>& x) const {
  if (!base().inside(x)) return false;
  for (const Plate<Dim>& p : plates_)
    if (x[0] >= p.x0 && x[0] <= p.x1 && !in_opening(p, x)) return false;
  return true;
}

// A plate is the product of [x0, x1] and the lateral plane less the open opening: the nearest
// point clamps x to [x0, x1] and, inside the opening, moves it to the opening's nearest edge.
template <int Dim> Vec<Dim> BaffledTank<Dim>::nearest_on_plate(const Plate<Dim>& p, const Vec<Dim>& x) const {
  Vec<Dim> q = x;
  q[0] = std::clamp(x[0], p.x0, p.x1);
  if (in_opening(p, x)) {
    int axis = 1;
    double best = std::numeric_limits<double>::infinity();
    for (int a = 1; a < Dim; ++a) {
      const double d = std::min(x[a] - p.lo[a], p.hi[a] - x[a]);
      if (d < best) best = d, axis = a;
    }
    q[axis] = x[axis] - p.lo[axis] <= p.hi[axis] - x[axis] ? p.lo[axis] : p.hi[axis];
  }
  return q;
}

template <int Dim> Vec<Dim> BaffledTank<Dim>::nearest_in_liquid(const Vec<Dim>& x) const {
  Vec<Dim> best = x;
  double d2 = std::numeric_limits<double>::infinity();
  for (const BoundingBox<Dim>& b : pieces_) {
    const Vec<Dim> q = clamp_to(b, x);
    const double e = (q - x).squaredNorm();
    if (e < d2) d2 = e, best = q;
    if (e == 0) break;
  }
  return best;
}

// In the liquid's closure the nearest point outside it is outside the base or in a plate, so the
// distance is the smaller of the base's and the plates' (ties: the base's wall).
template <int Dim> double BaffledTank<Dim>::inner_distance(const Vec<Dim>& x, Vec<Dim>* n) const {
  double sd = base().signed_distance(x);
  const Plate<Dim>* nearest = nullptr;
  Vec<Dim> q_nearest = x;
  for (const Plate<Dim>& p : plates_) {
    const Vec<Dim> q = nearest_on_plate(p, x);
    const double d = (q - x).norm();
    if (-d > sd) sd = -d, nearest = &p, q_nearest = q;
  }
  if (!n) return sd;
  if (!nearest) {
    *n = base().normal(x);
  } else if (sd < 0) {
    *n = (q_nearest - x) / (-sd); // towards the plate: out of the liquid
  } else {                        // on the plate's surface: its face, or the opening's edge
    const Plate<Dim>& p = *nearest;
    *n = Vec<Dim>::Zero();
    if (x[0] <= p.x0) (*n)[0] = 1;
    else if (x[0] >= p.x1) (*n)[0] = -1;
    else
      for (int a = 1; a < Dim && (*n).isZero(); ++a) {
        if (x[a] <= p.lo[a]) (*n)[a] = -1;
        else if (x[a] >= p.hi[a]) (*n)[a] = 1;
      }
  }
  return sd;
}

// Beyond the curved wall the distance is the cylinder's; strictly inside a plate (not in its
// opening) it is the depth to the plate's faces or to its opening; the larger of the two.
template <int Dim> double BaffledTank<Dim>::outer_distance(const Vec<Dim>& x, Vec<Dim>* away) const {
  double depth = 0;
  Vec<Dim> from_plate = Vec<Dim>::Zero();
  for (const Plate<Dim>& p : plates_) {
    if (!(x[0] > p.x0 && x[0] < p.x1) || in_opening(p, x)) continue;
    const double d0 = x[0] - p.x0, d1 = p.x1 - x[0];
    depth = std::min(d0, d1);
    from_plate = Vec<Dim>::Zero();
    from_plate[0] = d0 <= d1 ? 1.0 : -1.0;
    if (p.open) { // the nearest point of the opening's slab
      Vec<Dim> q = x;
      for (int a = 1; a < Dim; ++a) q[a] = std::clamp(x[a], p.lo[a], p.hi[a]);
      const double e = (x - q).norm();
      if (e < depth) depth = e, from_plate = (x - q) / e;
    }
    break; // the plates are apart: x is in one at most
  }
  const double beyond = cylinder_->signed_distance(x);
  if (beyond <= 0 && depth == 0) return 0.0;
  if (beyond >= depth) {
    if (away) *away = cylinder_->normal(x);
    return beyond;
  }
  if (away) *away = from_plate;
  return depth;
}

template <int Dim> double BaffledTank<Dim>::signed_distance(const Vec<Dim>& x) const {
  const double d = cylinder_ ? outer_distance(x, nullptr) : (nearest_in_liquid(x) - x).norm();
  return d > 0 ? d : inner_distance(x, nullptr);
}

template <int Dim> Vec<Dim> BaffledTank<Dim>::normal(const Vec<Dim>& x) const {
  if (cylinder_) {
    Vec<Dim> away;
    if (outer_distance(x, &away) > 0) return away;
  } else {
    const Vec<Dim> away = x - nearest_in_liquid(x);
    const double d = away.norm();
    if (d > 0) return away / d;
  }
  Vec<Dim> n;
  inner_distance(x, &n);
  return n;
}

template <int Dim> double BaffledTank<Dim>::volume_below(double z, double factor) const {
  constexpr int Z = z_axis<Dim>;
  if (cylinder_) {
    // The plate's section of the disc below z: its chord [R - s, R + s] at x, s = sqrt(R^2 - (x - R)^2),
    // below z, less the opening's part, integrated across the thickness.
    const double R = cylinder_->radius(), zc = std::clamp(z, 0.0, 2 * R);
    static constexpr double node[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                                       0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
    static constexpr double weight[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                         0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                         0.0622535239386479, 0.0271524594117541};
    double width = 1; // the lateral extent other than z (3D: W)
    if constexpr (Dim == 3) width = size_[1];
    double v = cylinder_->volume_below(zc, 1.0);
    for (const Plate<Dim>& p : plates_) {
      double across = 0, lo = 0, hi = 0; // the opening: its extent other than z, and along z
      if (p.open) {
        across = 1;
        if constexpr (Dim == 3) across = p.hi[1] - p.lo[1];
        lo = p.lo[Z];
        hi = p.hi[Z];
      }
      auto section = [&](double x) {
        const double s = std::sqrt(std::max(0.0, R * R - (x - R) * (x - R)));
        const double solid = std::max(0.0, std::min(zc, R + s) - (R - s));
        const double hole = std::max(0.0, std::min({zc, R + s, hi}) - std::max(R - s, lo));
        return width * solid - across * hole;
      };
      const double mid = 0.5 * (p.x0 + p.x1), half = 0.5 * (p.x1 - p.x0);
      double solid = 0;
      for (int k = 0; k < 8; ++k) solid += weight[k] * (section(mid - half * node[k]) + section(mid + half * node[k]));
      v -= half * solid;
    }
    return factor * v;
  }
  const double zc = std::clamp(z, 0.0, size_[Z]);
  double width = 1; // the lateral extent other than z (3D: W)
  if constexpr (Dim == 3) width = size_[1];
  double v = size_[0] * width * zc;
  for (const Plate<Dim>& p : plates_) {
    double solid = width * zc; // the plate's cross-section below z
    if (p.open) {
      double across = 1; // the opening's lateral extent other than z
      if constexpr (Dim == 3) across = p.hi[1] - p.lo[1];
      solid -= across * std::max(0.0, std::min(p.hi[Z], zc) - p.lo[Z]);
    }
    v -= (p.x1 - p.x0) * solid;
  }
  return factor * v;
}

template <int Dim> bool BaffledTank<Dim>::faces_near(const Vec<Dim>& x, double reach, NearFaces<Dim>& out) const {
  if (cylinder_ || !closed_) return false;
  out.count = 0;
  // Along x the walls of x's compartment: the box's end walls or the plates' faces; laterally the
  // box's. Per axis the nearer, as BoxTank.
  auto nearer = [&](int a, double lo, int lo_id, double hi, int hi_id) {
    add_nearer_wall(x, a, lo, lo_id, hi, hi_id, reach, out, [this](int id, const Vec<Dim>& y) { return face(id, y); });
  };
  const int n = static_cast<int>(plates_.size());
  int lo_p = -1, hi_p = -1; // the plates left and right of x
  for (int p = 0; p < n; ++p) {
    if (plates_[p].x1 < x[0]) lo_p = p;
    else if (hi_p < 0 && plates_[p].x0 > x[0]) hi_p = p;
  }
  nearer(0, lo_p < 0 ? 0.0 : plates_[lo_p].x1, lo_p < 0 ? 0 : 2 * Dim + 2 * lo_p + 1,
         hi_p < 0 ? size_[0] : plates_[hi_p].x0, hi_p < 0 ? 1 : 2 * Dim + 2 * hi_p);
  for (int a = 1; a < Dim; ++a) nearer(a, 0.0, 2 * a, size_[a], 2 * a + 1);
  return true;
}

template <int Dim> WallFace<Dim> BaffledTank<Dim>::face(int id, const Vec<Dim>& x) const {
  if (id < 2 * Dim) return box_.face(id, x);
  // Plate (id - 2 Dim) / 2: its face x = x0 seen from below (outward +x), or x = x1 from above.
  const Plate<Dim>& p = plates_[(id - 2 * Dim) / 2];
  const bool high = (id - 2 * Dim) % 2;
  WallFace<Dim> f{id, x, Vec<Dim>::Zero(), true};
  f.point[0] = high ? p.x1 : p.x0;
  f.normal[0] = high ? -1.0 : 1.0;
  return f;
}

template <int Dim> std::int8_t BaffledTank<Dim>::plate_side(int id) const {
  const int k = id - 2 * Dim;
  if (k < 0) return 0;
  return static_cast<std::int8_t>(k % 2 ? k / 2 + 1 : -(k / 2 + 1));
}

template <int Dim> PlateArrays<Dim>::PlateArrays(const BaffledTank<Dim>& tank) {
  const std::vector<Plate<Dim>>& plates = tank.plates();
  const BoundingBox<Dim> box = tank.bounding_box();
  n = static_cast<int>(plates.size());
  if (n > 127) throw std::invalid_argument("opaque plates: at most 127 baffles"); // int8 labels
  const double inf = std::numeric_limits<double>::infinity();
  for (const Plate<Dim>& q : plates) {
    x0.push_back(q.x0);
    x1.push_back(q.x1);
    for (int a = 0; a < Dim; ++a) {
      const bool lateral = a > 0 && q.open;
      lo.push_back(!lateral ? 0.0 : q.lo[a] <= box.lo[a] ? -inf : q.lo[a]);
      hi.push_back(!lateral ? 0.0 : q.hi[a] >= box.hi[a] ? inf : q.hi[a]);
    }
  }
}

template struct Plate<2>;
template struct Plate<3>;
template class BaffledTank<2>;
template class BaffledTank<3>;
template struct PlateArrays<2>;
template struct PlateArrays<3>;

} // namespace sloshsph

#pragma once
// Cell-list neighbour search with a skin (a Verlet list). For each query particle i in
// [0, n_query) it lists every j in [0, positions.size()), j != i, with |r_j - r_i| < radius + skin,
// as a CSR structure of bytes, each row sorted by the points' keys (`order`, ties and no keys: by j)
// and stored as the steps between its indices (row_codec.hpp: a quarter of the memory of 32-bit
// indices). The list stays complete for the radius as long as no
// query particle has moved more than skin / 2 since the build (`valid`); the pair loops skip the
// pairs beyond the radius. Because rows are sorted by key, the pairs within the radius are visited
// in the same order whenever the list was built: results do not depend on the rebuild times (a
// restart is bitwise identical) nor on the skin, and with keys that name the particles whatever
// their local indices (Particles::order) not on how they are split over processes either.
// The search is done twice (count, then fill) so that every thread writes only its own rows:
// the result does not depend on the number of OpenMP threads.
#include "core/types.hpp"
#include "neighbours/row_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sloshsph {

template <int Dim> class NeighbourList {
 public:
  void build(const std::vector<Vec<Dim>>& pos, std::size_t n_query, double radius, double skin = 0.0,
             const std::uint64_t* order = nullptr) {
    order_ = order;
    keys_follow_index_ = true;
    if (order)
      for (std::size_t i = 1; i < pos.size() && keys_follow_index_; ++i) keys_follow_index_ = order[i - 1] < order[i];
    const std::size_t n = pos.size();
    if (n >= (std::size_t{1} << 31)) throw std::runtime_error("neighbour search: 2^31 points or more on one process");
    radius_ = radius;
    skin_ = skin;
    n_points_ = n;
    built_ = true;
    half_skin_ = 0; // no skin: the list serves this evaluation only
    if (skin > 0) {
      // The build positions in single precision (memory): the rounding, at most eps |x|, is taken
      // off the allowed displacement, so the test stays conservative.
      resize_with_headroom(ref_, n_query);
      double x_max = 0;
      for (std::size_t i = 0; i < n_query; ++i) {
        ref_[i] = pos[i].template cast<float>();
        x_max = std::max(x_max, pos[i].cwiseAbs().maxCoeff());
      }
      half_skin_ = 0.5 * skin - 2.0 * std::numeric_limits<float>::epsilon() * x_max;
    }
    radius += skin; // the list radius
    // Cells a little larger than the radius: rounding in the cell index can then never put two
    // points closer than the radius two cells apart.
    cell_ = radius * (1.0 + 1e-10);
    // Bounding box of all points, one cell of margin.
    Vec<Dim> lo = Vec<Dim>::Constant(1e300), hi = Vec<Dim>::Constant(-1e300);
    for (std::size_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(pos[i]);
      hi = hi.cwiseMax(pos[i]);
    }
    if (n == 0) lo = hi = Vec<Dim>::Zero();
    lo_ = lo;
    std::size_t n_cells = 1;
    for (int a = 0; a < Dim; ++a) {
      const double cells = std::floor((hi[a] - lo[a]) / cell_) + 1;
      if (!(cells < 1e8))
        throw std::runtime_error(
            "neighbour search: particles spread over too many cells "
            "(a particle far outside the domain?)");
      dims_[a] = std::max(1, static_cast<int>(cells));
      n_cells *= static_cast<std::size_t>(dims_[a]);
    }
    if (n_cells > std::size_t{200000000})
      throw std::runtime_error("neighbour search: more than 2e8 cells (a particle far outside the domain?)");
    // Counting sort of particles into cells (stable: by index inside a cell).
    // The cell of a point is computed twice rather than stored (memory).
    resize_with_headroom(cell_start_, n_cells + 1);
    std::fill(cell_start_.begin(), cell_start_.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_index(pos[i]) + 1];
    for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
    resize_with_headroom(cell_particles_, n);
    resize_with_headroom(cell_fill_, n_cells);
    std::copy(cell_start_.begin(), cell_start_.end() - 1, cell_fill_.begin());
    for (std::size_t i = 0; i < n; ++i) cell_particles_[cell_fill_[cell_index(pos[i])]++] = static_cast<unsigned>(i);

    // Pass 1: the bytes of each row; pass 2: the rows (neighbours/row_codec.hpp).
    resize_with_headroom(offsets_, n_query + 1);
    offsets_[0] = 0;
    const double r2max = radius * radius;
    std::size_t entries = 0;
#pragma omp parallel reduction(+ : entries)
    {
      std::vector<unsigned> row; // this thread's row, gathered and sorted
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n_query; ++i) {
        gather_row(pos, i, r2max, row);
        std::size_t bytes = 0;
        unsigned last = 0;
        for (unsigned j : row) {
          bytes += gap_bytes(gap(last, j));
          last = j;
        }
        offsets_[i + 1] = bytes;
        entries += row.size();
      }
    }
    entries_ = entries;
    for (std::size_t i = 0; i < n_query; ++i) offsets_[i + 1] += offsets_[i];
    resize_with_headroom(bytes_, offsets_[n_query]);
#pragma omp parallel
    {
      std::vector<unsigned> row;
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n_query; ++i) {
        gather_row(pos, i, r2max, row);
        std::uint8_t* p = bytes_.data() + offsets_[i];
        unsigned last = 0;
        for (unsigned j : row) {
          p = put_gap(p, gap(last, j));
          last = j;
        }
      }
    }
    order_ = nullptr; // the keys are read during the build only
  }

  // True when the list can serve the points pos (the same count, the same n_query) for the radius:
  // no query point has moved more than skin / 2 since the build, so no pair can have come within
  // the radius unlisted. The images of the query points (ghosts) must move with their sources.
  // `stretch`: how much faster than its source a ghost can move (WallModel::image_stretch); a
  // pair of a particle and a ghost then closes by at most (1 + stretch) times the particle's
  // displacement, which must stay below the skin.
  bool valid(const std::vector<Vec<Dim>>& pos, std::size_t n_query, double stretch = 1.0) const {
    if (!built_ || half_skin_ <= 0 || pos.size() != n_points_ || n_query != this->n_query()) return false;
    const double limit = stretch == 1.0 ? half_skin_ : 2 * half_skin_ / (1 + stretch);
    double d2max = 0;
#pragma omp parallel for schedule(static) reduction(max : d2max)
    for (std::size_t i = 0; i < n_query; ++i)
      d2max = std::max(d2max, (pos[i] - ref_[i].template cast<double>()).squaredNorm());
    return d2max < limit * limit;
  }
  // The indices no longer mean the particles they meant (reordering, a new state): rebuild next time.
  void invalidate() { built_ = false; }

  std::size_t n_query() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  // Row i, in key order: `NeighbourRow r = nl.row(i); for (unsigned j; r.next(j);)`.
  NeighbourRow row(std::size_t i) const {
    return NeighbourRow(bytes_.data() + offsets_[i], bytes_.data() + offsets_[i + 1]);
  }
  std::size_t count(std::size_t i) const { // decodes the row
    std::size_t c = 0;
    NeighbourRow r = row(i);
    for (unsigned j; r.next(j);) ++c;
    return c;
  }
  std::vector<unsigned> neighbours(std::size_t i) const { // row i decoded (tests, diagnostics)
    std::vector<unsigned> v;
    NeighbourRow r = row(i);
    for (unsigned j; r.next(j);) v.push_back(j);
    return v;
  }
  std::size_t total() const { return entries_; } // neighbours in all rows
  // The rows themselves (for kernels that take plain pointers): row i is the bytes
  // [offsets()[i], offsets()[i + 1]) of rows().
  const std::size_t* offsets() const { return offsets_.data(); }
  const std::uint8_t* rows() const { return bytes_.data(); }
  double radius() const { return radius_; } // the interaction radius; the list reaches radius + skin
  double skin() const { return skin_; }
  double cell_size() const { return cell_; }

 private:
  std::size_t cell_index(const Vec<Dim>& x) const {
    std::size_t c = 0;
    for (int a = 0; a < Dim; ++a) {
      int k = static_cast<int>(std::floor((x[a] - lo_[a]) / cell_));
      k = std::clamp(k, 0, dims_[a] - 1);
      c = c * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(k);
    }
    return c;
  }

  // The neighbours of i within r2max (squared), sorted by key, then index.
  void gather_row(const std::vector<Vec<Dim>>& pos, std::size_t i, double r2max, std::vector<unsigned>& row) const {
    row.clear();
    for_each_candidate(pos, i, [&](std::size_t j) {
      if (j != i && (pos[j] - pos[i]).squaredNorm() < r2max) row.push_back(static_cast<unsigned>(j));
    });
    if (const std::uint64_t* key = order_)
      std::sort(row.begin(), row.end(),
                [key](unsigned a, unsigned b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
    else std::sort(row.begin(), row.end());
  }

  template <class Fn> void for_each_candidate(const std::vector<Vec<Dim>>& pos, std::size_t i, Fn&& fn) const {
    int k[3] = {0, 0, 0};
    for (int a = 0; a < Dim; ++a)
      k[a] = std::clamp(static_cast<int>(std::floor((pos[i][a] - lo_[a]) / cell_)), 0, dims_[a] - 1);
    const int d1 = Dim == 3 ? 1 : 0;
    for (int a = k[0] - 1; a <= k[0] + 1; ++a) {
      if (a < 0 || a >= dims_[0]) continue;
      for (int b = k[1] - 1; b <= k[1] + 1; ++b) {
        if (b < 0 || b >= dims_[1]) continue;
        for (int c = k[2] - d1; c <= k[2] + d1; ++c) {
          if (Dim == 3 && (c < 0 || c >= dims_[2])) continue;
          std::size_t cell = static_cast<std::size_t>(a) * dims_[1] + static_cast<std::size_t>(b);
          if constexpr (Dim == 3) cell = cell * dims_[2] + static_cast<std::size_t>(c);
          for (std::size_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) fn(cell_particles_[s]);
        }
      }
    }
  }

  double radius_ = 0, skin_ = 0, half_skin_ = 0, cell_ = 0;
  bool built_ = false;
  const std::uint64_t* order_ = nullptr; // the points' keys, during build()
  bool keys_follow_index_ = false;       // they increase with the index (one process)
  std::size_t n_points_ = 0;
  std::vector<Eigen::Matrix<float, Dim, 1>> ref_; // query positions at the build (skin > 0)
  Vec<Dim> lo_ = Vec<Dim>::Zero();
  int dims_[3] = {1, 1, 1};
  std::vector<std::size_t> cell_start_, cell_fill_;
  std::vector<unsigned> cell_particles_;
  std::vector<std::size_t> offsets_; // byte offsets of the rows in bytes_
  std::vector<std::uint8_t> bytes_;  // the rows, as gaps (row_codec.hpp)
  std::size_t entries_ = 0;
};

} // namespace sloshsph

#pragma once
// How a row of the neighbour list is stored: its indices, sorted, as the gaps between them (the
// first one from 0), each gap in as few bytes as it needs (7 bits a byte, the high bit saying that
// more follow: LEB128). Particles are sorted by cell, so most gaps are below 128 and take one byte
// instead of four; jumps to the next cell column or to the wall images take two or three. That is
// a quarter of the memory of the list, its largest array (docs/performance.md, "Memory").
// Plain bytes and no Eigen: the pair kernels read it.
#include <cstddef>
#include <cstdint>

namespace sloshsph {

// Bytes that encode the gap v.
inline std::size_t gap_bytes(unsigned v) {
  std::size_t n = 1;
  for (; v >= 128u; v >>= 7) ++n;
  return n;
}

// Writes the gap v at p; returns the byte after it.
inline std::uint8_t* put_gap(std::uint8_t* p, unsigned v) {
  for (; v >= 128u; v >>= 7) *p++ = static_cast<std::uint8_t>(v | 128u);
  *p++ = static_cast<std::uint8_t>(v);
  return p;
}

// One row, read in order: `for (unsigned j; row.next(j);)`.
class NeighbourRow {
 public:
  NeighbourRow(const std::uint8_t* begin, const std::uint8_t* end) : p_(begin), end_(end) {}
  [[gnu::always_inline]] bool next(unsigned& j) {
    if (p_ == end_) return false;
    unsigned v = *p_++;
    if (v >= 128u) { // a gap of 128 or more: rare
      v &= 127u;
      for (int s = 7;; s += 7) {
        const unsigned b = *p_++;
        v |= (b & 127u) << s;
        if (b < 128u) break;
      }
    }
    j_ += v;
    j = j_;
    return true;
  }

 private:
  const std::uint8_t *p_, *end_;
  unsigned j_ = 0;
};

} // namespace sloshsph

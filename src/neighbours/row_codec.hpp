#pragma once
// How a row of the neighbour list is stored: its indices, in the row's order, as the signed steps
// between them (the first one from 0), each step zigzag-coded (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...)
// in as few bytes as it needs (7 bits a byte, the high bit saying that more follow: LEB128). Rows
// are in the order of the particles' global keys (Particles::order), which on one process is the
// order of the indices; with a halo (MPI) a row steps back and forth between the owned and the halo
// range. Particles are sorted by cell, so most steps are below 64 and take one byte instead of
// four; jumps to the next cell column or to the wall images take two or three. That is a quarter
// of the memory of the list, its largest array (docs/performance.md, "Memory").
// Plain bytes and no Eigen: the pair kernels read it.
#include <cstddef>
#include <cstdint>

namespace sloshsph {

// The step from index `from` to index `to`, zigzag-coded (indices are below 2^31).
inline unsigned gap(unsigned from, unsigned to) {
  const auto d = static_cast<int>(to - from);
  return (static_cast<unsigned>(d) << 1) ^ static_cast<unsigned>(d >> 31);
}

// Bytes that encode the coded step v.
inline std::size_t gap_bytes(unsigned v) {
  std::size_t n = 1;
  for (; v >= 128u; v >>= 7) ++n;
  return n;
}

// Writes the coded step v at p; returns the byte after it.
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
    if (v >= 128u) { // a step of 64 or more: rare
      v &= 127u;
      for (int s = 7;; s += 7) {
        const unsigned b = *p_++;
        v |= (b & 127u) << s;
        if (b < 128u) break;
      }
    }
    j_ += (v >> 1) ^ (0u - (v & 1u)); // the zigzag undone, modulo 2^32
    j = j_;
    return true;
  }

 private:
  const std::uint8_t *p_, *end_;
  unsigned j_ = 0;
};

} // namespace sloshsph

#pragma once
// How a row of the neighbour list is stored: its indices, in the row's order, as the steps between
// them (the first one from 0) modulo 2^32, each in as few bytes as it needs (7 bits a byte, the
// high bit saying that more follow: LEB128). Rows are in the order of the particles' keys
// (Particles::order), which on one process is the order of the indices: every step is forward, and
// particles sorted by cell make most of them below 128, one byte instead of four; jumps to the next
// cell column or to the wall images take two or three. That is a quarter of the memory of the
// list, its largest array (docs/performance.md, "Memory"). With a halo (MPI) a row steps back and
// forth between the owned and the halo range: a step back is a large number modulo 2^32 (five
// bytes), rare, and decoded by the same addition (no sign to undo in the kernels' loop).
// Plain bytes and no Eigen: the pair kernels read it.
#include <cstddef>
#include <cstdint>

namespace sloshsph {

// The step from index `from` to index `to`, modulo 2^32.
inline unsigned gap(unsigned from, unsigned to) { return to - from; }

// Bytes that encode the step v.
inline std::size_t gap_bytes(unsigned v) {
  std::size_t n = 1;
  for (; v >= 128u; v >>= 7) ++n;
  return n;
}

// Writes the step v at p; returns the byte after it.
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
    if (v >= 128u) { // a step of 128 or more: rare
      v &= 127u;
      for (int s = 7;; s += 7) {
        const unsigned b = *p_++;
        v |= (b & 127u) << s;
        if (b < 128u) break;
      }
    }
    j_ += v; // modulo 2^32: a step back too
    j = j_;
    return true;
  }

 private:
  const std::uint8_t *p_, *end_;
  unsigned j_ = 0;
};

} // namespace sloshsph

#pragma once
// Particles as fixed-size byte records, for what MPI moves of them: the halo exchanges
// (mpi_halo_sync.hpp), the migration and the output gather (run/simulation.cpp). A record is the
// named fields of one particle, their bytes one after the other (the fields are plain values).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace sloshsph {

// The bytes of one record of the fields f... of P.
template <class P, class... T> constexpr std::size_t record_size(std::vector<T> P::*...) {
  return (0 + ... + sizeof(T));
}

// The records of the particles `index` (any container of indices), in that order.
template <class P, class Index, class... T>
std::vector<std::uint8_t> pack_records(const P& p, const Index& index, std::vector<T> P::*... f) {
  std::vector<std::uint8_t> out(index.size() * record_size(f...));
  std::uint8_t* o = out.data();
  for (const std::size_t i : index)
    ((std::memcpy(o, static_cast<const void*>(&(p.*f)[i]), sizeof(T)), o += sizeof(T)), ...);
  return out;
}

// Records into the particles [first, first + in.size() / record_size), which must exist.
template <class P, class... T>
void unpack_records(P& p, std::size_t first, const std::vector<std::uint8_t>& in, std::vector<T> P::*... f) {
  const std::size_t size = record_size(f...), n = size ? in.size() / size : 0;
  const std::uint8_t* q = in.data();
  for (std::size_t h = first; h < first + n; ++h)
    ((std::memcpy(static_cast<void*>(&(p.*f)[h]), q, sizeof(T)), q += sizeof(T)), ...);
}

} // namespace sloshsph

#pragma once
// HDF5 and file helpers shared by the snapshot and checkpoint writers: RAII identifiers, checked
// calls that name the file and object, quiet error stacks, datasets written and read by rows
// (one process, or a group of them with MPI-IO: file_group.hpp), attributes, atomic files.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include <system_error>

#include <fmt/format.h>
#include <hdf5.h>

#include "io/atomic_file.hpp"
#include "io/file_group.hpp"
#include <unistd.h>

namespace sloshsph::h5util {

namespace fs = std::filesystem;
using fileutil::os_error;
using fileutil::write_file_atomically;

inline constexpr hsize_t kChunkBytes = 1u << 20; // target chunk size of the datasets

// ---------------------------------------------------------------------------------------------- HDF5

// Owns one HDF5 identifier; closes it with the matching H5?close.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  H5Id(H5Id&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      (void)close();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = -1;
    }
    return *this;
  }
  ~H5Id() { (void)close(); }
  hid_t get() const { return id_; }
  // Closes now; the return value of the H5?close call (0 when already closed).
  herr_t close() {
    herr_t r = 0;
    if (id_ >= 0) r = closer_(id_);
    id_ = -1;
    return r;
  }

 private:
  hid_t id_;
  Closer closer_;
};

// HDF5 1.10 frees a file's structures when the flush inside H5Fclose fails (a full disk) but keeps
// its identifier; the library's atexit handler (H5_term_library) then closes that identifier again
// and dereferences freed memory: the segfault in H5F__close_cb of issue 56. Every file this
// program opens is closed by H5Id before exit, so the handler has nothing else to do: it is not
// installed. H5dont_atexit only works before the library initialises, so it is called before
// the first HDF5 call (H5Quiet precedes every one here).
inline void h5_no_atexit() {
  static const bool done = (H5dont_atexit(), true);
  (void)done;
}

// Turns HDF5's automatic error printing off for its lifetime: failures become exceptions that carry the
// innermost messages of the error stack instead.
class H5Quiet {
 public:
  H5Quiet() {
    h5_no_atexit();
    if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0) func_ = nullptr;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  H5Quiet(const H5Quiet&) = delete;
  H5Quiet& operator=(const H5Quiet&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

inline herr_t collect_h5_error(unsigned n, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<std::string*>(client);
  if (n < 3 && err != nullptr) {
    if (!out->empty()) *out += "; ";
    *out += fmt::format("{}(): {}", err->func_name != nullptr ? err->func_name : "?",
                        err->desc != nullptr ? err->desc : "?");
  }
  return 0;
}

inline std::string h5_error_stack() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_h5_error, &text);
  H5Eclear2(H5E_DEFAULT);
  std::replace(text.begin(), text.end(), '\n', ' '); // HDF5 embeds ctime() strings
  return text.empty() ? std::string("no HDF5 error message") : text;
}

// Checks the return values of the HDF5 calls on one file. `object` names what the call was about
// ("dataset '/velocity'", "attribute 'time'"); empty for the file itself.
struct H5Check {
  std::string file;
  [[noreturn]] void fail(std::string_view what, std::string_view object) const {
    const std::string stack = h5_error_stack();
    // A full disk, said first: HDF5's own text buries it in the driver's write report.
    if (stack.find("errno = 28,") != std::string::npos || stack.find(std::strerror(ENOSPC)) != std::string::npos)
      throw std::runtime_error(fmt::format("cannot write '{}': {} ({}{}{} failed; HDF5: {})", file,
                                           std::strerror(ENOSPC), object, object.empty() ? "" : ": ", what, stack));
    throw std::runtime_error(
        fmt::format("HDF5 error in '{}'{}{}: {} failed: {}", file, object.empty() ? "" : ", ", object, what, stack));
  }
  hid_t id(hid_t v, std::string_view what, std::string_view object) const {
    if (v < 0) fail(what, object);
    return v;
  }
  void ok(herr_t r, std::string_view what, std::string_view object) const {
    if (r < 0) fail(what, object);
  }
};

inline bool deflate_encoder_available() {
  static const bool available = [] {
    H5Quiet quiet;
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) return false;
    unsigned config = 0;
    if (H5Zget_filter_info(H5Z_FILTER_DEFLATE, &config) < 0) return false;
    return (config & H5Z_FILTER_CONFIG_ENCODE_ENABLED) != 0;
  }();
  return available;
}

// The file access list of a group: MPI-IO for several processes (every HDF5 call that changes
// the file's structure is then collective), the default driver for one.
inline H5Id file_access(const H5Check& c, const FileGroup& g) {
  H5Id fapl(c.id(H5Pcreate(H5P_FILE_ACCESS), "creating the file access property list", ""), H5Pclose);
  if (g.parallel()) c.ok(H5Pset_fapl_mpio(fapl.get(), MPI_Comm_f2c(g.comm), MPI_INFO_NULL), "selecting MPI-IO", "");
  return fapl;
}

// A new file (truncated) whose root group records no times, like the datasets (write_dataset).
inline H5Id create_file(const H5Check& c, const std::string& path, const char* what, const FileGroup& g = {}) {
  H5Id fcpl(c.id(H5Pcreate(H5P_FILE_CREATE), "creating the file creation property list", ""), H5Pclose);
  c.ok(H5Pset_obj_track_times(fcpl.get(), false), "disabling the object times", "");
  const H5Id fapl = file_access(c, g);
  return H5Id(c.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), what, ""), H5Fclose);
}

inline H5Id open_file(const H5Check& c, const std::string& path, const FileGroup& g = {}) {
  const H5Id fapl = file_access(c, g);
  return H5Id(c.id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), "opening", ""), H5Fclose);
}

// The transfer list of a group's reads and writes: collective (the filters need it).
inline H5Id transfer(const H5Check& c, const FileGroup& g, const std::string& object) {
  H5Id dxpl(c.id(H5Pcreate(H5P_DATASET_XFER), "creating the transfer property list", object), H5Pclose);
  if (g.parallel()) c.ok(H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE), "selecting collective I/O", object);
  return dxpl;
}

// The file and memory selections of `rows` (of `components` values each) of a dataset's space.
inline void select_rows(const H5Check& c, hid_t file_space, H5Id& mem_space, Rows rows, int components,
                        const std::string& object) {
  const int rank = components == 1 ? 1 : 2;
  const hsize_t start[2] = {static_cast<hsize_t>(rows.offset), 0};
  const hsize_t count[2] = {static_cast<hsize_t>(rows.count), static_cast<hsize_t>(components)};
  if (rows.count == 0) {
    c.ok(H5Sselect_none(file_space), "selecting no rows", object);
    mem_space = H5Id(c.id(H5Screate(H5S_NULL), "creating the memory space", object), H5Sclose);
    return;
  }
  c.ok(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr), "selecting the rows", object);
  mem_space = H5Id(c.id(H5Screate_simple(rank, count, nullptr), "creating the memory space", object), H5Sclose);
}

// Dataset `name` of rows.total rows of `components` values; `data` holds this process's rows.
// Every process of the group calls it (collective), with the same name, types and total.
inline void write_dataset(const H5Check& c, hid_t file, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* data, Rows rows, int components, int gzip_level, const FileGroup& g = {}) {
  const std::string path = "/" + name;
  const std::string object = fmt::format("dataset '{}'", path);
  const int rank = components == 1 ? 1 : 2;
  const std::size_t n = rows.total;
  const hsize_t dims[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(components)};
  H5Id space(c.id(H5Screate_simple(rank, dims, nullptr), "creating the dataspace", object), H5Sclose);
  H5Id dcpl(c.id(H5Pcreate(H5P_DATASET_CREATE), "creating the creation property list", object), H5Pclose);
  // No modification times in the file: the same data give the same bytes (runs on any number of
  // ranks and threads are compared byte for byte).
  c.ok(H5Pset_obj_track_times(dcpl.get(), false), "disabling the object times", object);
  // Parallel HDF5 allocates a dataset's space when it is created; one process does the same, with
  // no fill values, so that the file is the same bytes whoever writes it.
  c.ok(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY), "setting the allocation time", object);
  c.ok(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), "disabling fill values", object);
  if (n > 0) { // a chunked layout needs a non-empty extent; an empty dataset stays contiguous
    const hsize_t rows_per_chunk =
        std::clamp<hsize_t>(kChunkBytes / (8u * static_cast<hsize_t>(components)), 1, static_cast<hsize_t>(n));
    const hsize_t chunk[2] = {rows_per_chunk, static_cast<hsize_t>(components)};
    c.ok(H5Pset_chunk(dcpl.get(), rank, chunk), "setting the chunk size", object);
    if (gzip_level > 0 && deflate_encoder_available()) {
      c.ok(H5Pset_shuffle(dcpl.get()), "setting the shuffle filter", object);
      c.ok(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(gzip_level)), "setting gzip compression", object);
    }
  }
  H5Id dset(c.id(H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                 "creating", object),
            H5Dclose);
  if (n > 0) {
    H5Id mem(-1, H5Sclose);
    select_rows(c, space.get(), mem, rows, components, object);
    const H5Id dxpl = transfer(c, g, object);
    static const char none = 0; // HDF5 wants a buffer even where nothing is selected
    c.ok(H5Dwrite(dset.get(), mem_type, mem.get(), space.get(), dxpl.get(), rows.count > 0 ? data : &none), "writing",
         object);
  }
  c.ok(dset.close(), "closing", object);
}

// The same for one process's data: all rows its own.
inline void write_dataset(const H5Check& c, hid_t file, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* data, std::size_t n, int components, int gzip_level) {
  write_dataset(c, file, name, file_type, mem_type, data, Rows::all(n), components, gzip_level);
}

// The number of rows of a dataset.
inline std::size_t extent(const H5Check& c, hid_t dset, const std::string& object) {
  H5Id space(c.id(H5Dget_space(dset), "reading the dataspace", object), H5Sclose);
  hsize_t dims[2] = {0, 0};
  c.id(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "reading the extent", object);
  return static_cast<std::size_t>(dims[0]);
}

// Rows [first, first + count) of the open one-component dataset `dset` (`object` names it).
template <class T> std::vector<T> read_selection(const H5Check& c, hid_t dset, const std::string& object,
                                                 hid_t mem_type, std::size_t first, std::size_t count,
                                                 const FileGroup& g) {
  std::vector<T> v(count);
  H5Id space(c.id(H5Dget_space(dset), "reading the dataspace", object), H5Sclose);
  H5Id mem(-1, H5Sclose);
  select_rows(c, space.get(), mem, Rows{first, count, 0}, 1, object);
  const H5Id dxpl = transfer(c, g, object);
  static char none = 0; // HDF5 wants a buffer even where nothing is selected
  c.ok(H5Dread(dset, mem_type, mem.get(), space.get(), dxpl.get(), count > 0 ? static_cast<void*>(v.data()) : &none),
       "reading", object);
  return v;
}

// Rows [first, first + count) of a one-component dataset of at least first + count rows; every
// process of the group calls it.
template <class T> std::vector<T> read_rows(const H5Check& c, hid_t file, const std::string& name, hid_t mem_type,
                                            std::size_t first, std::size_t count, const FileGroup& g = {}) {
  const std::string path = "/" + name, object = "dataset '" + path + "'";
  H5Id dset(c.id(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "opening", object), H5Dclose);
  if (first + count > extent(c, dset.get(), object))
    throw std::runtime_error(fmt::format("'{}': {} holds fewer than {} values", c.file, object, first + count));
  return read_selection<T>(c, dset.get(), object, mem_type, first, count, g);
}

// A whole one-component dataset.
template <class T> std::vector<T> read_all(const H5Check& c, hid_t file, const std::string& name, hid_t mem_type,
                                           const FileGroup& g = {}) {
  const std::string path = "/" + name, object = "dataset '" + path + "'";
  H5Id dset(c.id(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "opening", object), H5Dclose);
  return read_selection<T>(c, dset.get(), object, mem_type, 0, extent(c, dset.get(), object), g);
}

inline void write_scalar_attribute(const H5Check& c, hid_t loc, const char* name, hid_t file_type, hid_t mem_type,
                                   const void* value) {
  const std::string object = fmt::format("attribute '{}' of '/'", name);
  H5Id space(c.id(H5Screate(H5S_SCALAR), "creating the dataspace", object), H5Sclose);
  H5Id attr(c.id(H5Acreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), "creating", object),
            H5Aclose);
  c.ok(H5Awrite(attr.get(), mem_type, value), "writing", object);
  c.ok(attr.close(), "closing", object);
}

} // namespace sloshsph::h5util

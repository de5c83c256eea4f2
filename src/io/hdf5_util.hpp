#pragma once
// HDF5 and file helpers shared by the snapshot and checkpoint writers: RAII identifiers, checked
// calls that name the file and object, quiet error stacks, datasets, attributes, atomic files.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <hdf5.h>

#include "io/atomic_file.hpp"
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

// A new file (truncated) whose root group records no times, like the datasets (write_dataset).
inline H5Id create_file(const H5Check& c, const std::string& path, const char* what) {
  H5Id fcpl(c.id(H5Pcreate(H5P_FILE_CREATE), "creating the file creation property list", ""), H5Pclose);
  c.ok(H5Pset_obj_track_times(fcpl.get(), false), "disabling the object times", "");
  return H5Id(c.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), what, ""), H5Fclose);
}

inline void write_dataset(const H5Check& c, hid_t file, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* data, std::size_t n, int components, int gzip_level) {
  const std::string path = "/" + name;
  const std::string object = fmt::format("dataset '{}'", path);
  const int rank = components == 1 ? 1 : 2;
  const hsize_t dims[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(components)};
  H5Id space(c.id(H5Screate_simple(rank, dims, nullptr), "creating the dataspace", object), H5Sclose);
  H5Id dcpl(c.id(H5Pcreate(H5P_DATASET_CREATE), "creating the creation property list", object), H5Pclose);
  // No modification times in the file: the same data give the same bytes (runs on any number of
  // ranks and threads are compared byte for byte).
  c.ok(H5Pset_obj_track_times(dcpl.get(), false), "disabling the object times", object);
  if (n > 0) { // a chunked layout needs a non-empty extent; an empty dataset stays contiguous
    const hsize_t rows =
        std::clamp<hsize_t>(kChunkBytes / (8u * static_cast<hsize_t>(components)), 1, static_cast<hsize_t>(n));
    const hsize_t chunk[2] = {rows, static_cast<hsize_t>(components)};
    c.ok(H5Pset_chunk(dcpl.get(), rank, chunk), "setting the chunk size", object);
    if (gzip_level > 0 && deflate_encoder_available()) {
      c.ok(H5Pset_shuffle(dcpl.get()), "setting the shuffle filter", object);
      c.ok(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(gzip_level)), "setting gzip compression", object);
    }
  }
  H5Id dset(c.id(H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                 "creating", object),
            H5Dclose);
  if (n > 0) c.ok(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing", object);
  c.ok(dset.close(), "closing", object);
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

#pragma once
// Small file helpers of the writers: readable errno text, and a file replaced atomically.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

namespace sloshsph::fileutil {

namespace fs = std::filesystem;

inline std::string os_error(int err) { return err != 0 ? std::string(std::strerror(err)) : std::string("I/O error"); }

// Renames the complete file tmp over path (readers see the old file or the new one); on failure
// tmp is removed and the error thrown.
inline void rename_over(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
  }
}

// Calls write(tmp) to make the file under the name <path>.tmp, then renames it over path. A failed
// write (a full disk) leaves no partial file behind, under either name, and passes its error on.
template <class Write> void replace_atomically(const std::string& path, Write&& write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  rename_over(tmp, path);
}

// Writes `content` to <path>.tmp, syncs it and renames it over `path`: readers see the old or the new file.
inline void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  errno = 0;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error(fmt::format("cannot open '{}' for writing: {}", tmp, os_error(errno)));
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = std::fflush(f) == 0 && ok;
  int err = ok ? 0 : errno;
  if (ok && ::fsync(::fileno(f)) != 0 && errno != EINVAL) {
    ok = false;
    err = errno;
  }
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  std::error_code ec;
  if (!ok) {
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp, os_error(err)));
  }
  rename_over(tmp, path);
}

} // namespace sloshsph::fileutil

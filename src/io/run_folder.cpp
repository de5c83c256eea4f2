#include "io/run_folder.hpp"

#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <filesystem>
#include <fmt/format.h>

namespace sloshsph {

namespace fs = std::filesystem;

RunFolder::RunFolder(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw FolderError(fmt::format("output folder '{}' exists and is not a folder", dir_));
  if (fs::exists(lock_path(), ec)) lock(false);
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RunFolder::lock_path() const { return (fs::path(dir_) / ".lock").string(); }

void RunFolder::lock(bool create) {
  const std::string path = lock_path();
  errno = 0;
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
  if (fd < 0) throw FolderError(fmt::format("cannot open the lock file '{}': {}", path, fileutil::os_error(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[256] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (err != EWOULDBLOCK) throw FolderError(fmt::format("cannot lock '{}': {}", path, fileutil::os_error(err)));
    std::string who(buf, n > 0 ? std::size_t(n) : 0);
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    throw FolderError(
        fmt::format("output folder '{}' is in use by another run ({}; lock file {}): wait for it to "
                    "end or stop it, or choose another folder",
                    dir_, who.empty() ? "holder unknown" : who, path));
  }
  fd_ = fd;
}

std::vector<std::string> RunFolder::present(const std::vector<std::string>& names) const {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& n : names)
    if (fs::exists(fs::symlink_status(fs::path(dir_) / n, ec))) out.push_back(n);
  return out;
}

void RunFolder::claim() {
  if (fd_ < 0) {
    fs::create_directories(dir_);
    lock(true);
  }
  char host[HOST_NAME_MAX + 1] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  const std::string who = fmt::format("pid {} on host {}\n", ::getpid(), host[0] ? host : "unknown");
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, who.data(), who.size(), 0) != ssize_t(who.size()))
    throw FolderError(fmt::format("cannot write the lock file '{}': {}", lock_path(), fileutil::os_error(errno)));
}

void RunFolder::remove(const std::vector<std::string>& names) const {
  for (const auto& n : present(names)) fs::remove_all(fs::path(dir_) / n);
}

} // namespace sloshsph

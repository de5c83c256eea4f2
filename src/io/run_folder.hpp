#pragma once
// A run's output folder: one run at a time, and nothing replaced unless asked. The lock is an
// exclusive flock on <folder>/.lock, held for the life of the process (the kernel drops it when
// the process ends, however it ends); the file names the process that holds it. The file stays
// after the run: removing it would race a process that has just opened it.
#include <stdexcept>
#include <string>
#include <vector>

namespace sloshsph {

// A folder that cannot be used: locked by another run, not a folder, or holding results.
struct FolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunFolder {
 public:
  // Takes the lock of an existing <dir>/.lock, writing nothing; FolderError naming the holder
  // (pid and host) when another process holds it, or when `dir` exists and is not a folder.
  explicit RunFolder(std::string dir);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // The entries of `names` that exist in the folder.
  std::vector<std::string> present(const std::vector<std::string>& names) const;
  // Creates the folder and its .lock as needed, takes the lock if not held yet (FolderError if
  // another process took it since) and records this process in the file. The first write.
  void claim();
  // Removes the entries of `names` (files or folders); after claim().
  void remove(const std::vector<std::string>& names) const;
  const std::string& directory() const { return dir_; }
  std::string lock_path() const;

 private:
  void lock(bool create);
  std::string dir_;
  int fd_ = -1;
};

} // namespace sloshsph

#pragma once
// Runs a shell command, or the sloshsph binary with `args`, with stdout and stderr into `log`; the
// exit code (-1 when it did not exit normally): for the command-line tests.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace sloshsph::test_support {
inline int run_shell(const std::string& command, const std::filesystem::path& log) {
  const int status = std::system(("(" + command + ") > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
inline int run_cli(const std::string& args, const std::filesystem::path& log) {
  return run_shell(std::string(SLOSHSPH_BINARY) + " " + args, log);
}
} // namespace sloshsph::test_support

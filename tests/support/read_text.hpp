#pragma once
// The whole content of a text file ("" if it cannot be read): for the tests' messages and checks.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sloshsph::test_support {
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
} // namespace sloshsph::test_support

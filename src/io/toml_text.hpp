#pragma once
// Values as TOML text and as the case file's messages print them; shared by the case reader, its
// schema and to_toml.
#include <string>
#include <string_view>
#include <vector>

namespace sloshsph {

// Shortest text that reads back to the same double ("0.1", "-1", "5e-05").
std::string num(double v);

// A TOML float literal that reads back to exactly `v`: "40.0", "0.0154", "5e-5", "inf".
std::string toml_float(double v);

// A TOML basic string, quotes included, any byte escaped that TOML does not take as is.
std::string quote(std::string_view s);

std::string join(const std::vector<std::string_view>& v, std::string_view sep);

} // namespace sloshsph
